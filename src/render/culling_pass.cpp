#include "render/culling_pass.h"

#include <algorithm>
#include <string>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "gpu/vk_check.h"
#include "render/specialisation.h"
#include "shared.h"

namespace render {

VkExtent2D tile_grid(VkExtent2D image) {
    return {(image.width + TILE_SIZE - 1) / TILE_SIZE, (image.height + TILE_SIZE - 1) / TILE_SIZE};
}

TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, bool listed) {
    TileLists lists;
    lists.tiles = tile_grid(image);
    const VkDeviceSize tiles = listed ? VkDeviceSize(lists.tiles.width) * lists.tiles.height : 1;
    // All lists are one storage buffer: large images get shorter lists so that it stays within
    // maxStorageBufferRange (lavapipe: 128 MiB, i.e. 1024 per tile up to about 3840x2160).
    const VkDeviceSize fit = ctx.properties.limits.maxStorageBufferRange / (tiles * sizeof(uint32_t));
    lists.capacity = listed ? uint32_t(std::min<VkDeviceSize>(TILE_LIGHT_CAPACITY, fit)) : 1;
    if (listed && lists.capacity < 64)
        throw gpu::VulkanError("image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                               " is too large for the tile lists on " + ctx.device_name() + " (maxStorageBufferRange " +
                               std::to_string(ctx.properties.limits.maxStorageBufferRange) + "); use a smaller --size");
    lists.counts = gpu::create_host_buffer(ctx, tiles * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    lists.indices = gpu::create_host_buffer(ctx, tiles * lists.capacity * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    return lists;
}

const gpu::Pipeline& CullingPass::pipeline(GBufferPrecision precision, uint32_t capacity) {
    const auto key = std::pair(precision, capacity);
    auto it = pipelines_.find(key);
    if (it != pipelines_.end()) return it->second;
    gpu::PipelineInterface iface;
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    iface.bindings = {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, cs, nullptr},
                      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {2, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, cs, nullptr},
                      {3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr},
                      {4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr}};
    Specialisation spec = unspecialised();
    spec[SPEC_TILE_CAPACITY] = capacity;
    const auto spirv = precision == GBufferPrecision::fp32 ? gpu::shaders::cull_comp() : gpu::shaders::cull_fp16_comp();
    return pipelines_.emplace(key, gpu::create_compute_pipeline(ctx_, spirv, iface, spec)).first->second;
}

void CullingPass::record(VkCommandBuffer cmd, const GBuffer& g, const LightBuffer& lights,
                         const gpu::Buffer& frame_params, const TileLists& lists) {
    // The previous frame's lighting pass read the lists: finish those reads before rewriting.
    for (const gpu::Buffer* b : {&lists.counts, &lists.indices})
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

    const gpu::Pipeline& pipeline = this->pipeline(g.precision, lists.capacity);
    gpu::DescriptorWrites writes;
    writes.uniform_buffer(0, frame_params.buffer)
        .storage_image(1, g.position.view)
        .texel_buffer(2, lights.view.view)
        .storage_buffer(3, lists.counts.buffer)
        .storage_buffer(4, lists.indices.buffer);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline, writes);
    vkCmdDispatch(cmd, lists.tiles.width, lists.tiles.height, 1);

    for (const gpu::Buffer* b : {&lists.counts, &lists.indices})
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
}

}  // namespace render
