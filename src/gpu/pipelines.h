// Pipelines from embedded SPIR-V. Descriptors are pushed (VK_KHR_push_descriptor): each pass
// binds a handful of resources once per frame, so pools and sets would only add bookkeeping.
#pragma once

#include <cstdint>
#include <deque>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/handle.h"

namespace gpu {

struct Context;

// Members die in reverse order: the pipeline, its layout, then the set layout.
struct Pipeline {
    Handle<VkDescriptorSetLayout, vkDestroyDescriptorSetLayout> set_layout;
    Handle<VkPipelineLayout, vkDestroyPipelineLayout> layout;
    Handle<VkPipeline, vkDestroyPipeline> pipeline;
    std::string name;                                    // the pass, for errors
    std::vector<VkDescriptorSetLayoutBinding> bindings;  // set 0, as its layout has them
    std::vector<std::string> binding_names;              // parallel to `bindings`; may be empty
};

// One entry of a pass's binding table: binding k of set 0 is the table's k-th entry. The table is
// the C++ side's one list of what a pass binds: its set layout is made from it, its descriptors are
// pushed in its order (descriptors_in_order), and pipeline creation checks it against the SPIR-V.
struct Binding {
    VkDescriptorType type;
    const char* name;  // as in the shader, for errors
};

// The descriptor types the passes' tables use, by short names.
namespace binding {
inline constexpr VkDescriptorType uniform = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
inline constexpr VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
inline constexpr VkDescriptorType texels = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
inline constexpr VkDescriptorType image = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
}  // namespace binding

// What a shader reads: set 0's bindings (pushed) and one push-constant range. A binding whose
// stageFlags are 0 takes the stages whose SPIR-V declares it. Pipeline creation throws
// InterfaceError (gpu/spirv_reflect.h), naming `name` and the binding, where the bindings and the
// shaders' differ.
struct PipelineInterface {
    std::string name;  // the pass
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    std::vector<std::string> binding_names;  // parallel to `bindings`; may be empty
    uint32_t push_constant_size = 0;
    VkShaderStageFlags push_constant_stages = 0;
};

// The interface of a pass from its binding table; stages from the SPIR-V.
PipelineInterface pass_interface(std::string name, std::span<const Binding> table, uint32_t push_constant_size = 0,
                                 VkShaderStageFlags push_constant_stages = 0);

// Specialisation constants with ids 0, 1, 2, ... in order, each a 32-bit value.
Pipeline create_compute_pipeline(const Context& ctx, std::span<const uint32_t> spirv, const PipelineInterface& iface,
                                 std::span<const uint32_t> specialisation = {});

struct GraphicsPipelineDesc {
    std::span<const uint32_t> vertex_spirv, fragment_spirv;
    std::vector<VkVertexInputAttributeDescription> attributes;  // all from binding 0
    uint32_t vertex_stride = 0;
    std::vector<VkFormat> color_formats;
    VkFormat depth_format = VK_FORMAT_UNDEFINED;
    std::span<const uint32_t> specialisation;  // ids 0, 1, 2, ..., for both stages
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
    // `range` bytes from `offset` (VK_WHOLE_SIZE: the rest).
    DescriptorWrites& storage_buffer(uint32_t binding, VkBuffer buffer, VkDeviceSize offset = 0,
                                     VkDeviceSize range = VK_WHOLE_SIZE);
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

// A resource for one binding, its descriptor type taken from the pipeline's layout.
struct Descriptor {
    enum class Kind { buffer, image, texel_buffer, sampled_image } kind;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0, range = VK_WHOLE_SIZE;  // of `buffer` (a storage buffer's part)
    VkImageView view = VK_NULL_HANDLE;
    VkBufferView texel_view = VK_NULL_HANDLE;
    VkSampler sampler = VK_NULL_HANDLE;
    Descriptor(VkBuffer b) : kind(Kind::buffer), buffer(b) {}
    Descriptor(VkBuffer b, VkDeviceSize o, VkDeviceSize r) : kind(Kind::buffer), buffer(b), offset(o), range(r) {}
    Descriptor(VkImageView v) : kind(Kind::image), view(v) {}
    Descriptor(VkBufferView t) : kind(Kind::texel_buffer), texel_view(t) {}
    Descriptor(VkSampler s, VkImageView v) : kind(Kind::sampled_image), view(v), sampler(s) {}
    template <typename T, void (*destroy)(VkDevice, T, const VkAllocationCallbacks*)>
    Descriptor(const Handle<T, destroy>& handle) : Descriptor(T(handle)) {}
};

// Writes of bindings first, first + 1, ... of `pipeline`'s set 0, one descriptor each, typed by
// its layout. Throws InterfaceError naming the pass and the binding where a descriptor does not
// fit its binding's type or the layout has no such binding.
DescriptorWrites descriptors_in_order(const Pipeline& pipeline, std::initializer_list<Descriptor> descriptors,
                                      uint32_t first = 0);

// Pushes set 0 for `pipeline` (VK_KHR_push_descriptor). Throws InterfaceError where a write's
// binding or type is not the layout's.
void push_descriptors(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point, const Pipeline& pipeline,
                      const DescriptorWrites& writes);

}  // namespace gpu
