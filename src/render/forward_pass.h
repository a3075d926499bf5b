// Forward pass: the lecture's shading models rendered directly, for comparison with deferred.
//   flat:          the model per vertex; each triangle takes its first (provoking) vertex's colour
//   gouraud:       the model per vertex; colours interpolated across the triangle
//   forward-phong: positions and normals interpolated; the model per fragment
// All three share shaders/phong.glsl with the deferred path, and apply fog per fragment.
#pragma once

#include <map>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/light_buffer.h"
#include "render/scene_geometry.h"
#include "render/specialisation.h"

namespace render {

inline constexpr VkFormat forward_color_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat forward_depth_format = VK_FORMAT_D32_SFLOAT;

struct ForwardTarget {
    gpu::Image color, depth;
};
ForwardTarget create_forward_target(const gpu::Context& ctx, VkExtent2D extent);

class ForwardPass {
public:
    explicit ForwardPass(const gpu::Context& ctx) : ctx_(ctx) {}
    // What the pass needs handed over: colour (blended: read too) and depth attachments, cleared.
    static gpu::PassUses uses(const ForwardTarget& target);
    // `spec[SPEC_FORWARD_MODE]` picks the shading model. Expects uses(target) handed over. Clears
    // to `clear` (background or fog colour, alpha 0); leaves the colour image written.
    void record(VkCommandBuffer cmd, const Specialisation& spec, const ForwardTarget& target, const SceneGeometry& geometry,
                const LightBuffer& lights, const gpu::Buffer& frame_params, const glm::vec4& clear);

private:
    // `accumulate`: the pipeline of the second and later light ranges (GraphicsPipelineDesc).
    const gpu::Pipeline& pipeline(const Specialisation& spec, bool accumulate);
    const gpu::Context& ctx_;
    std::map<std::pair<Specialisation, bool>, gpu::Pipeline> pipelines_;
};

}  // namespace render
