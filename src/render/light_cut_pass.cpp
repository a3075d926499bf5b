#include "render/light_cut_pass.h"

#include "gpu/commands.h"
#include "gpu/shader_library.h"
#include "render/compute_step.h"
#include "shared.h"

namespace render {
namespace {

// Each step's bindings, in binding order (shaders/tile_surface.comp, light_cut.comp).
using namespace gpu::binding;
constexpr gpu::Binding surface_bindings[] = {{uniform, "FrameBlock"}, {image, "g_position"}, {image, "g_normal"},
                                             {image, "g_albedo"},     {image, "g_specular"}, {storage, "Surfaces"}};
constexpr gpu::Binding cut_bindings[] = {{uniform, "FrameBlock"}, {storage, "Surfaces"}, {texels, "nodes"},
                                         {texels, "lights"},      {storage, "Lists"},    {storage, "ListPool"},
                                         {storage, "PoolUse"}};

}  // namespace

gpu::PassUses LightCutPass::uses(const GBuffer& g, const TileLists& l) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::compute_read});
    uses.buffers = {{&l.surfaces, gpu::use::compute_read_write},
                    {&l.lists, gpu::use::compute_read_write},
                    {&l.pool, gpu::use::compute_read_write},
                    {&l.pool_used, gpu::use::cleared_then_compute}};
    return uses;
}

const gpu::Pipeline& LightCutPass::surface_pipeline(GBufferPrecision precision) {
    auto it = surface_pipelines_.find(precision);
    if (it != surface_pipelines_.end()) return it->second;
    const auto spirv =
        precision == GBufferPrecision::fp32 ? gpu::shaders::tile_surface_comp() : gpu::shaders::tile_surface_fp16_comp();
    return surface_pipelines_.emplace(precision, create_compute_step(ctx_, "tile_surface", spirv, surface_bindings, 0))
        .first->second;
}

void LightCutPass::record(VkCommandBuffer cmd, const GBuffer& g, const LightTree& tree, const LightBuffer& lights,
                          const gpu::Buffer& frame_params, const TileLists& l) {
    if (!cut_pipeline_)
        cut_pipeline_ =
            create_compute_step(ctx_, "light_cut", gpu::shaders::light_cut_comp(), cut_bindings, sizeof(shared::TreeCut));
    zero_for_compute(cmd, l.pool_used);  // the pool is handed out from zero each frame

    const shared::TreeCut push{tree.leaf_base, tree.lights, lights.count,
                               tree.oriented ? 1u : 0u};  // as the lighting pass's
    const gpu::Pipeline& surface = surface_pipeline(g.precision);
    bind_compute_step(
        ctx_, cmd, surface,
        {frame_params.buffer, g.position.view, g.normal.view, g.albedo.view, g.specular.view, l.surfaces.buffer});
    vkCmdDispatch(cmd, groups(l.tiles.width, CULL_GROUP), groups(l.tiles.height, CULL_GROUP), 1);
    written_for_compute(cmd, {&l.surfaces});

    bind_compute_step(ctx_, cmd, *cut_pipeline_,
                      {frame_params.buffer, l.surfaces.buffer, tree.view.view, lights.view.view, l.lists.buffer,
                       l.pool.buffer, l.pool_used.buffer});
    vkCmdPushConstants(cmd, cut_pipeline_->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, groups(l.tiles.width, CULL_GROUP), groups(l.tiles.height, CULL_GROUP), 1);
}

}  // namespace render
