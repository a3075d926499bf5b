// What a shader binds, read from its SPIR-V words (OpDecorate DescriptorSet/Binding and the
// variables' types), and the check that a pipeline's set layout matches it: a pass that binds what
// its shader lacks, or misses what it has, fails at pipeline creation instead of drawing garbage.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace gpu {

struct ShaderBinding {
    uint32_t set = 0, binding = 0;
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    std::string name;  // the variable's (or, for a nameless block, its block type's) OpName
};

// The descriptor bindings `spirv` declares, in the order of its variables. Throws InterfaceError on
// words that are not SPIR-V or a descriptor of a type this project does not use.
std::vector<ShaderBinding> reflect_bindings(std::span<const uint32_t> spirv);

struct InterfaceError : std::logic_error {
    using std::logic_error::logic_error;
};

// A layout binding's name, for errors (empty: none given).
struct NamedBinding {
    VkDescriptorSetLayoutBinding binding;
    std::string name;
};

// Throws InterfaceError naming `pipeline` and the binding where `layout` (set 0) and the union of
// `stages`' bindings differ: a binding the shaders lack, one they have that the layout lacks, a type
// or (where the layout names it) a name that differs, or a set other than 0 (the only set, pushed).
void check_interface(const std::string& pipeline, std::span<const std::span<const uint32_t>> stages,
                     std::span<const NamedBinding> layout);

const char* descriptor_type_name(VkDescriptorType type);

}  // namespace gpu
