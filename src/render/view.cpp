#include "render/view.h"

#include <cstring>
#include <stdexcept>

#include "render/frame_params.h"
#include "render/lighting_pass.h"
#include "shared.h"

namespace render {

GpuScene upload_scene(const gpu::Context& ctx, std::shared_ptr<const scene::PreparedScene> scene, glm::dvec3 origin) {
    auto geometry = std::make_shared<const SceneGeometry>(upload_geometry(ctx, scene->scene(), origin));
    LightBuffer lights = upload_lights(ctx, scene->scene(), origin);
    return {std::move(scene), origin, std::move(geometry), std::move(lights), nullptr};
}

void add_light_tree(const gpu::Context& ctx, GpuScene& g) {
    if (!g.tree) g.tree = std::make_shared<LightTree>(upload_light_tree(ctx, g.scene(), g.origin));
}

GpuScene with_lights(const gpu::Context& ctx, const GpuScene& g, scene::PreparedScene moved) {
    const scene::Scene& s = moved.scene();
    if (s.point_lights.size() + s.directional_lights.size() != g.lights.count ||
        (g.tree && s.point_lights.size() != g.tree->lights))
        throw std::logic_error("with_lights: the moved scene has other lights than the uploaded one");
    LightBuffer lights = upload_lights(ctx, s, g.origin);
    GpuScene out{std::make_shared<const scene::PreparedScene>(std::move(moved)), g.origin, g.geometry, std::move(lights),
                 nullptr};
    if (g.tree && g.tree->refittable) {
        out.tree = g.tree;
        out.tree_refit = true;
    } else if (g.tree) {
        add_light_tree(ctx, out);
    }
    return out;
}

ViewTargets create_view_targets(const gpu::Context& ctx, Method method, VkExtent2D extent, GBufferPrecision precision,
                                uint32_t light_count, uint32_t pool_entries) {
    const MethodPasses m = method_passes(method);
    ViewTargets t;
    t.method = method;
    t.extent = extent;
    t.precision = precision;
    if (m.gbuffer) t.gbuffer = create_gbuffer(ctx, extent, precision);
    if (m.lighting) {
        t.lit = create_lighting_output(ctx, extent);
        t.error_bound = create_error_bound_image(ctx, m.light_cut ? extent : VkExtent2D{1, 1});
        const TileListUse use = m.culling ? TileListUse::culled : m.light_cut ? TileListUse::cut : TileListUse::unused;
        t.lists = create_tile_lists(ctx, extent, use, light_count, pool_entries);
    }
    if (m.forward_mode >= 0) t.forward = create_forward_target(ctx, extent);
    return t;
}

FrameInputs create_frame_inputs(const gpu::Context& ctx, VkExtent2D extent) {
    const VkExtent2D tiles = tile_grid(extent);
    // The parameters: a few hundred bytes the host writes before each frame. The statistics: the
    // host reads them after every frame (the viewer's overlay), and the lighting pass writes them
    // with one atomic per subgroup, not per pixel, so they are read back where they are written.
    return {gpu::create_buffer(ctx, sizeof(shared::FrameParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               gpu::BufferMemory::uniform),
            gpu::create_buffer(ctx, VkDeviceSize(tiles.width) * tiles.height * sizeof(shared::TileStats),
                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                               gpu::BufferMemory::readback),
            create_tile_continuation(ctx, extent)};
}

void write_frame_params(FrameInputs& inputs, const scene::Scene& scene, uint32_t light_count, glm::dvec3 origin) {
    const shared::FrameParams params = make_frame_params(scene, light_count, origin);
    std::memcpy(inputs.params.mapped, &params, sizeof(params));
}

}  // namespace render
