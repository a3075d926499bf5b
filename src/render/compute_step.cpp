#include "render/compute_step.h"

#include "gpu/commands.h"
#include "render/specialisation.h"

namespace render {

gpu::Pipeline create_compute_step(const gpu::Context& ctx, std::span<const uint32_t> spirv,
                                  std::initializer_list<VkDescriptorType> bindings, uint32_t push_constant_size) {
    constexpr VkShaderStageFlags compute = VK_SHADER_STAGE_COMPUTE_BIT;
    gpu::PipelineInterface iface;
    uint32_t binding = 0;
    for (VkDescriptorType type : bindings) iface.bindings.push_back({binding++, type, 1, compute, nullptr});
    iface.push_constant_size = push_constant_size;
    iface.push_constant_stages = push_constant_size ? compute : 0;
    return gpu::create_compute_pipeline(ctx, spirv, iface, unspecialised());
}

void written_for_compute(VkCommandBuffer cmd, std::initializer_list<const gpu::Buffer*> buffers,
                         VkPipelineStageFlags2 extra_stage, VkAccessFlags2 extra_access) {
    for (const gpu::Buffer* b : buffers)
        gpu::buffer_barrier(cmd, b->buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | extra_stage,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | extra_access);
}

}  // namespace render
