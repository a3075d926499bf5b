// Pipelines from embedded SPIR-V. Descriptors are pushed (VK_KHR_push_descriptor): each pass
// binds a handful of resources once per frame, so pools and sets would only add bookkeeping.
#pragma once

#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

namespace gpu {

struct Context;

struct Pipeline {
    VkDevice device = VK_NULL_HANDLE;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;

    Pipeline() = default;
    Pipeline(Pipeline&& o) noexcept { swap(o); }
    Pipeline& operator=(Pipeline&& o) noexcept { swap(o); return *this; }
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;
    ~Pipeline();
    void swap(Pipeline& o) noexcept {
        std::swap(device, o.device); std::swap(pipeline, o.pipeline);
        std::swap(layout, o.layout); std::swap(set_layout, o.set_layout);
    }
};

// What a shader reads: set 0's bindings (pushed) and one push-constant range.
struct PipelineInterface {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    uint32_t push_constant_size = 0;
    VkShaderStageFlags push_constant_stages = 0;
};

// Specialization constants with ids 0, 1, 2, ... in order, each a 32-bit value.
Pipeline create_compute_pipeline(const Context& ctx, std::span<const uint32_t> spirv, const PipelineInterface& iface,
                                 std::span<const uint32_t> specialization = {});

struct GraphicsPipelineDesc {
    std::span<const uint32_t> vertex_spirv, fragment_spirv;
    std::vector<VkVertexInputAttributeDescription> attributes;  // all from binding 0
    uint32_t vertex_stride = 0;
    std::vector<VkFormat> color_formats;
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    std::span<const uint32_t> specialization;  // ids 0, 1, 2, ..., for both stages
    // Adds its colour (not alpha) to the attachments where the depth equals the stored one, and
    // writes no depth: a later draw of the same triangles with more of a sum (light ranges).
    bool accumulate = false;
};
Pipeline create_graphics_pipeline(const Context& ctx, const GraphicsPipelineDesc& desc, const PipelineInterface& iface);

// The writes of one push-descriptor update of set 0, built binding by binding. The buffer, image
// and view infos they point to live in this object: it moves (deques keep their elements' addresses)
// but never copies, which would leave the copy's writes pointing into the original.
class DescriptorWrites {
public:
    DescriptorWrites() = default;
    DescriptorWrites(DescriptorWrites&&) = default;
    DescriptorWrites& operator=(DescriptorWrites&&) = default;
    DescriptorWrites(const DescriptorWrites&) = delete;
    DescriptorWrites& operator=(const DescriptorWrites&) = delete;

    DescriptorWrites& uniform_buffer(uint32_t binding, VkBuffer buffer);
    DescriptorWrites& storage_buffer(uint32_t binding, VkBuffer buffer);
    DescriptorWrites& storage_image(uint32_t binding, VkImageView view);  // in GENERAL layout
    DescriptorWrites& texel_buffer(uint32_t binding, VkBufferView view);
    DescriptorWrites& sampled_image(uint32_t binding, VkSampler sampler, VkImageView view);  // SHADER_READ_ONLY_OPTIMAL
    const std::vector<VkWriteDescriptorSet>& writes() const { return writes_; }

private:
    VkWriteDescriptorSet& add(uint32_t binding, VkDescriptorType type);
    std::vector<VkWriteDescriptorSet> writes_;
    std::deque<VkDescriptorBufferInfo> buffers_;  // deques: the writes keep pointers into them
    std::deque<VkDescriptorImageInfo> images_;
    std::deque<VkBufferView> views_;
};

// Pushes set 0 for `pipeline` (VK_KHR_push_descriptor).
void push_descriptors(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point, const Pipeline& pipeline,
                      const DescriptorWrites& writes);

}  // namespace gpu
