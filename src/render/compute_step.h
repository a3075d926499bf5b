// What the compute steps of the culling, light cut and lighting passes share: a pipeline from the step's
// binding table (binding k = the k-th entry; checked against the SPIR-V), and the barrier between
// one step and the next.
#pragma once

#include <initializer_list>
#include <span>

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace render {

inline uint32_t groups(uint32_t items, uint32_t per_group) { return (items + per_group - 1) / per_group; }

gpu::Pipeline create_compute_step(const gpu::Context& ctx, const char* name, std::span<const uint32_t> spirv,
                                  std::span<const gpu::Binding> bindings, uint32_t push_constant_size = 0);

// Binds `pipeline` and pushes `descriptors` to its bindings 0, 1, 2, ...
void bind_compute_step(const gpu::Context& ctx, VkCommandBuffer cmd, const gpu::Pipeline& pipeline,
                       std::initializer_list<gpu::Descriptor> descriptors);

// Zeroes counters the pass's dispatches then read and write (its use: gpu::use::cleared_then_compute).
void zero_for_compute(VkCommandBuffer cmd, const gpu::Buffer& counter);

// The buffers a step wrote, made visible to the next compute step of the same pass (and
// `extra_*`). What the passes after it read, the frame hands over (gpu::hand_over).
void written_for_compute(VkCommandBuffer cmd, std::initializer_list<const gpu::Buffer*> buffers,
                         VkPipelineStageFlags2 extra_stage = VK_PIPELINE_STAGE_2_NONE,
                         VkAccessFlags2 extra_access = VK_ACCESS_2_NONE);

}  // namespace render
