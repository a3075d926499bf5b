#include "render/culling_pass.h"

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "shared.h"

namespace render {

VkExtent2D tile_grid(VkExtent2D image) {
    return {(image.width + TILE_SIZE - 1) / TILE_SIZE, (image.height + TILE_SIZE - 1) / TILE_SIZE};
}

TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, bool listed) {
    TileLists lists;
    lists.tiles = tile_grid(image);
    const VkDeviceSize tiles = listed ? VkDeviceSize(lists.tiles.width) * lists.tiles.height : 1;
    const VkDeviceSize capacity = listed ? TILE_LIGHT_CAPACITY : 1;
    lists.counts = gpu::create_host_buffer(ctx, tiles * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    lists.indices = gpu::create_host_buffer(ctx, tiles * capacity * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    return lists;
}

CullingPass::CullingPass(const gpu::Context& ctx) : ctx_(ctx) {
    gpu::PipelineInterface iface;
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    iface.bindings = {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, cs, nullptr},
                      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {2, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, cs, nullptr},
                      {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr},
                      {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr}};
    pipelines_[int(GBufferPrecision::fp32)] = gpu::create_compute_pipeline(ctx, gpu::shaders::cull_comp(), iface);
    pipelines_[int(GBufferPrecision::fp16)] = gpu::create_compute_pipeline(ctx, gpu::shaders::cull_fp16_comp(), iface);
}

void CullingPass::record(VkCommandBuffer cmd, const GBuffer& g, const LightBuffer& lights,
                         const gpu::Buffer& frame_params, const TileLists& lists) {
    // The previous frame's lighting pass read the lists: finish those reads before rewriting.
    for (const gpu::Buffer* b : {&lists.counts, &lists.indices})
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

    VkDescriptorBufferInfo frame_info{frame_params.buffer, 0, VK_WHOLE_SIZE};
    VkDescriptorImageInfo position{VK_NULL_HANDLE, g.position.view, VK_IMAGE_LAYOUT_GENERAL};
    VkDescriptorBufferInfo counts{lists.counts.buffer, 0, VK_WHOLE_SIZE}, indices{lists.indices.buffer, 0, VK_WHOLE_SIZE};
    std::vector<VkWriteDescriptorSet> writes(5, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET});
    const VkDescriptorType types[] = {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                      VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                      VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    for (uint32_t i = 0; i < 5; ++i) {
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = types[i];
    }
    writes[0].pBufferInfo = &frame_info;
    writes[1].pImageInfo = &position;
    writes[2].pTexelBufferView = &lights.view.view;
    writes[3].pBufferInfo = &counts;
    writes[4].pBufferInfo = &indices;

    const gpu::Pipeline& pipeline = pipelines_[int(g.precision)];
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline, writes);
    vkCmdDispatch(cmd, lists.tiles.width, lists.tiles.height, 1);

    for (const gpu::Buffer* b : {&lists.counts, &lists.indices})
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
}

}  // namespace render
