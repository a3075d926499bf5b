#include "render/forward_pass.h"

#include <string>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "gpu/vk_check.h"

namespace render {
namespace {

// shaders/forward.vert and forward.frag's bindings, in binding order; the texture is pushed per draw.
constexpr gpu::Binding forward_bindings[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "FrameBlock"},
                                             {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, "lights"},
                                             {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, "albedo_texture"}};
constexpr uint32_t forward_texture_binding = 2;

}  // namespace

ForwardTarget create_forward_target(const gpu::Context& ctx, VkExtent2D extent) {
    return {gpu::create_image(ctx, extent, forward_color_format,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                                  VK_IMAGE_USAGE_STORAGE_BIT),  // the viewer's presentation reads it in compute
            gpu::create_image(ctx, extent, forward_depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT)};
}

gpu::PassUses ForwardPass::uses(const ForwardTarget& target) {
    return {{{&target.color, gpu::use::color_attachment_blend, true}, {&target.depth, gpu::use::depth_attachment, true}},
            {}};
}

const gpu::Pipeline& ForwardPass::pipeline(const Specialisation& spec, bool accumulate) {
    const auto key = std::pair(spec, accumulate);
    auto it = pipelines_.find(key);
    if (it != pipelines_.end()) return it->second;
    const gpu::PipelineInterface iface = gpu::pass_interface("forward", forward_bindings, sizeof(shared::ForwardDraw),
                                                             VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);
    gpu::GraphicsPipelineDesc desc;
    desc.vertex_spirv = gpu::shaders::forward_vert();
    desc.fragment_spirv = gpu::shaders::forward_frag();
    desc.attributes = vertex_attributes();
    desc.vertex_stride = sizeof(Vertex);
    desc.color_formats = {forward_color_format};
    desc.depth_format = forward_depth_format;
    desc.specialisation = spec;
    desc.accumulate = accumulate;
    if (accumulate) {  // blending an RGBA32F attachment is optional in Vulkan; lavapipe and GPUs we know have it
        VkFormatProperties props;
        vkGetPhysicalDeviceFormatProperties(ctx_.physical_device, forward_color_format, &props);
        if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BLEND_BIT))
            throw gpu::VulkanError(ctx_.device_name() +
                                   " cannot blend RGBA32F attachments, which the forward methods need past " +
                                   std::to_string(LIGHTS_PER_DISPATCH) + " lights; use a deferred method");
    }
    return pipelines_.emplace(key, gpu::create_graphics_pipeline(ctx_, desc, iface)).first->second;
}

void ForwardPass::record(VkCommandBuffer cmd, const Specialisation& spec, const ForwardTarget& target,
                         const SceneGeometry& geometry, const LightBuffer& lights, const gpu::Buffer& frame_params,
                         const glm::vec4& clear) {
    gpu::begin_rendering(cmd, target.color.extent, {{target.color.view, {{clear.r, clear.g, clear.b, clear.a}}}},
                         target.depth.view);
    // Every triangle once per light range (llvmpipe's loop limit): the first range draws as
    // usual, the later ones add their lights where the depth equals the first's.
    const std::vector<shared::LightRange> ranges = light_ranges(lights.count);
    for (size_t r = 0; r < ranges.size(); ++r) {
        const gpu::Pipeline& p = pipeline(spec, r > 0);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p.pipeline);
        gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p,
                              gpu::descriptors_in_order(p, {frame_params.buffer, lights.view.view}));
        VkDeviceSize offset = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, geometry.vertices.buffer.ptr(), &offset);
        vkCmdBindIndexBuffer(cmd, geometry.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
        for (const SceneGeometry::Draw& draw : geometry.draws) {
            gpu::push_descriptors(
                ctx_, cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, p,
                gpu::descriptors_in_order(p, {texture_descriptor(geometry, draw)}, forward_texture_binding));
            const shared::ForwardDraw constants{draw.material, ranges[r]};
            vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                               sizeof(constants), &constants);
            vkCmdDrawIndexed(cmd, draw.index_count, 1, draw.first_index, 0, 0);
        }
    }
    vkCmdEndRendering(cmd);
}

}  // namespace render
