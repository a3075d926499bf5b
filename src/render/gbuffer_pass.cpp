#include "render/gbuffer_pass.h"

#include <cstdio>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "render/specialisation.h"

namespace render {
namespace {

// shaders/gbuffer.vert and gbuffer.frag's bindings, in binding order; the texture is pushed per draw.
constexpr gpu::Binding gbuffer_bindings[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "FrameBlock"},
                                             {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, "albedo_texture"}};
constexpr uint32_t gbuffer_texture_binding = 1;

constexpr VkImageUsageFlags gbuffer_color_usage =
    VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;

}  // namespace

VkFormat gbuffer_geometry_format(GBufferPrecision precision) {
    return precision == GBufferPrecision::fp32 ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
}

int gbuffer_bytes_per_pixel(GBufferPrecision precision) {
    const int geometry = precision == GBufferPrecision::fp32 ? 16 : 8;
    return 2 * geometry + 8 + 8 + 4;  // position, normal, albedo, specular, depth
}

std::string fp16_gbuffer_problem(const SceneGeometry& geometry) {
    if (geometry.max_vertex_distance <= fp16_distance_limit) return "";
    char line[160];
    std::snprintf(line, sizeof line,
                  "the scene reaches %.6g units from the camera, beyond the %.6g (65504 / 2) that fp16 positions hold",
                  geometry.max_vertex_distance, fp16_distance_limit);
    return line;
}

GBuffer create_gbuffer(const gpu::Context& ctx, VkExtent2D extent, GBufferPrecision precision) {
    GBuffer g;
    g.precision = precision;
    g.position = gpu::create_image(ctx, extent, gbuffer_geometry_format(precision), gbuffer_color_usage);
    g.normal = gpu::create_image(ctx, extent, gbuffer_geometry_format(precision), gbuffer_color_usage);
    g.albedo = gpu::create_image(ctx, extent, gbuffer_albedo_format, gbuffer_color_usage);
    g.specular = gpu::create_image(ctx, extent, gbuffer_specular_format, gbuffer_color_usage);
    g.depth = gpu::create_image(ctx, extent, gbuffer_depth_format, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
    return g;
}

gpu::PassUses GBufferPass::uses(const GBuffer& g) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::color_attachment_write, true});
    uses.images.push_back({&g.depth, gpu::use::depth_attachment, true});
    return uses;
}

const gpu::Pipeline& GBufferPass::pipeline(GBufferPrecision precision, bool textured) {
    const auto key = std::pair(precision, textured);
    auto it = pipelines_.find(key);
    if (it != pipelines_.end()) return it->second;
    const gpu::PipelineInterface iface =
        gpu::pass_interface("gbuffer", gbuffer_bindings, sizeof(shared::GpuMaterial), VK_SHADER_STAGE_FRAGMENT_BIT);
    Specialisation spec = unspecialised();
    spec[SPEC_ALBEDO_TEXTURE] = textured;

    gpu::GraphicsPipelineDesc desc;
    desc.vertex_spirv = gpu::shaders::gbuffer_vert();
    desc.fragment_spirv = gpu::shaders::gbuffer_frag();
    desc.attributes = vertex_attributes();
    desc.vertex_stride = sizeof(Vertex);
    desc.depth_format = gbuffer_depth_format;
    const VkFormat geometry = gbuffer_geometry_format(precision);
    desc.color_formats = {geometry, geometry, gbuffer_albedo_format, gbuffer_specular_format};
    desc.specialisation = spec;
    return pipelines_.emplace(key, gpu::create_graphics_pipeline(ctx_, desc, iface)).first->second;
}

void GBufferPass::record(VkCommandBuffer cmd, const GBuffer& g, const SceneGeometry& geometry,
                         const gpu::Buffer& frame_params) {
    // Cleared to zero everywhere: coverage 0 marks the background.
    std::vector<gpu::ColorTarget> colors;
    for (const gpu::Image* image : g.color_images()) colors.push_back({image->view});
    gpu::begin_rendering(cmd, g.position.extent, colors, g.depth.view);

    const gpu::Pipeline& pipeline = this->pipeline(g.precision, geometry.textured);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline,
                          gpu::descriptors_in_order(pipeline, {frame_params.buffer}));
    VkDeviceSize offset = 0;
    vkCmdBindVertexBuffers(cmd, 0, 1, geometry.vertices.buffer.ptr(), &offset);
    vkCmdBindIndexBuffer(cmd, geometry.indices.buffer, 0, VK_INDEX_TYPE_UINT32);
    for (const SceneGeometry::Draw& draw : geometry.draws) {
        gpu::push_descriptors(
            ctx_, cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline,
            gpu::descriptors_in_order(pipeline, {texture_descriptor(geometry, draw)}, gbuffer_texture_binding));
        vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(draw.material), &draw.material);
        vkCmdDrawIndexed(cmd, draw.index_count, 1, draw.first_index, 0, 0);
    }
    vkCmdEndRendering(cmd);
}

}  // namespace render
