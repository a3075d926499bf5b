#include "render/compute_step.h"

#include "gpu/commands.h"
#include "render/specialisation.h"

namespace render {

gpu::Pipeline create_compute_step(const gpu::Context& ctx, const char* name, std::span<const uint32_t> spirv,
                                  std::span<const gpu::Binding> bindings, uint32_t push_constant_size) {
    const gpu::PipelineInterface iface =
        gpu::pass_interface(name, bindings, push_constant_size, push_constant_size ? VK_SHADER_STAGE_COMPUTE_BIT : 0);
    return gpu::create_compute_pipeline(ctx, spirv, iface, unspecialised());
}

void bind_compute_step(const gpu::Context& ctx, VkCommandBuffer cmd, const gpu::Pipeline& pipeline,
                       std::initializer_list<gpu::Descriptor> descriptors) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
    gpu::push_descriptors(ctx, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline,
                          gpu::descriptors_in_order(pipeline, descriptors));
}

void zero_for_compute(VkCommandBuffer cmd, const gpu::Buffer& counter) {
    vkCmdFillBuffer(cmd, counter.buffer, 0, VK_WHOLE_SIZE, 0);
    gpu::buffer_barrier(cmd, counter.buffer, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
}

void written_for_compute(VkCommandBuffer cmd, std::initializer_list<const gpu::Buffer*> buffers,
                         VkPipelineStageFlags2 extra_stage, VkAccessFlags2 extra_access) {
    for (const gpu::Buffer* b : buffers)
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | extra_stage,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | extra_access);
}

}  // namespace render
