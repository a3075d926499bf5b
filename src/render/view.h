// What `Renderer::record` draws with, split by how long each part lives, so that every front
// door (render, bench, the viewer) drives the same passes:
//   GpuScene     the scene on the GPU, uploaded once: kept while the camera, size or method change
//   ViewTargets  the images and lists one method needs at one size and G-buffer precision
//   FrameInputs  what the host writes before a frame and reads after it: one per frame in flight
#pragma once

#include <memory>
#include <optional>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "render/culling_pass.h"
#include "render/forward_pass.h"
#include "render/gbuffer_pass.h"
#include "render/light_buffer.h"
#include "render/light_tree.h"
#include "render/lighting_pass.h"
#include "render/method.h"
#include "render/scene_geometry.h"
#include "render/specialisation.h"
#include "scene/prepared_scene.h"

namespace render {

struct GpuScene {
    // What was uploaded; shared, not copied (a million lights are 112 MB on the host).
    std::shared_ptr<const scene::PreparedScene> prepared;
    glm::dvec3 origin{0.0};  // world position of the GPU's (0, 0, 0): the camera at upload
    // Shared by the copies with_lights makes: lights that move leave the triangles where they are.
    std::shared_ptr<const SceneGeometry> geometry;
    LightBuffer lights;
    // Of the point lights, for deferred-tree: built by add_light_tree when a method first needs it
    // (other methods do not pay for it: 37 ms at 65536 lights).
    // Shared by the copies with_lights makes where the GPU refits it to their lights (tree_refit).
    std::shared_ptr<LightTree> tree;
    // The tree holds the lights of an earlier copy: the light_tree_build pass refits it to these
    // (render/light_tree_refit_pass.h) in every frame recorded with this copy.
    bool tree_refit = false;

    const scene::Scene& scene() const { return prepared->scene(); }
};
// Uploads `scene` relative to `origin`.
GpuScene upload_scene(const gpu::Context& ctx, std::shared_ptr<const scene::PreparedScene> scene, glm::dvec3 origin);
// Builds and uploads g.tree unless it is there already.
void add_light_tree(const gpu::Context& ctx, GpuScene& g);
// `g` with the lights of `moved` (the same scene at another time: as many lights, the same
// geometry). Where `g` has a light tree, the copy shares it to be refitted on the GPU (tree_refit)
// where the tree allows (LightTree::refittable), else has one rebuilt on the host. `g`'s own
// light buffer is left for the frames that still read it; its prepared scene is not read.
GpuScene with_lights(const gpu::Context& ctx, const GpuScene& g, scene::PreparedScene moved);

struct ViewTargets {
    Method method = Method::deferred;
    VkExtent2D extent{};
    GBufferPrecision precision = GBufferPrecision::fp32;
    std::optional<GBuffer> gbuffer;  // deferred methods
    std::optional<gpu::Image> lit;   // the compute lighting's output
    // With `lit`: deferred-tree's proven relative error bound per pixel (R32F); 1x1 for the other
    // methods, which bind but never write it.
    std::optional<gpu::Image> error_bound;
    std::optional<TileLists> lists;  // bound by both lighting methods, filled by the tiled one
    std::optional<ForwardTarget> forward;
    // Image `record` leaves the method's linear radiance in (RGBA32F; a reader asks gpu::hand_over
    // for the layout it needs); null for `reference`.
    const gpu::Image* color() const { return lit ? &*lit : forward ? &forward->color : nullptr; }
};
// Only what `method` uses is created. `pool_entries` as RenderOptions::pool_entries.
ViewTargets create_view_targets(const gpu::Context& ctx, Method method, VkExtent2D extent, GBufferPrecision precision,
                                uint32_t light_count, uint32_t pool_entries = 0);

struct FrameInputs {
    gpu::Buffer params;             // FrameParams (uniform)
    gpu::Buffer stats;              // TileStats per tile, written by the lighting pass
    ContinuationBuffers continued;  // the lighting pass's tiles past its first light range
};
FrameInputs create_frame_inputs(const gpu::Context& ctx, VkExtent2D extent);
// Writes the camera and settings of `scene` (positions relative to `origin`) into `inputs.params`.
void write_frame_params(FrameInputs& inputs, const scene::Scene& scene, uint32_t light_count, glm::dvec3 origin);

}  // namespace render
