#include "gpu/spirv_reflect.h"

#include <algorithm>
#include <map>

namespace gpu {
namespace {

// The few SPIR-V enumerants the reflection reads (SPIR-V specification, section 3).
constexpr uint32_t spirv_magic = 0x07230203;
constexpr uint32_t op_name = 5, op_decorate = 71, op_type_image = 25, op_type_sampler = 26, op_type_sampled_image = 27,
                   op_type_array = 28, op_type_runtime_array = 29, op_type_struct = 30, op_type_pointer = 32,
                   op_variable = 59;
constexpr uint32_t decoration_block = 2, decoration_buffer_block = 3, decoration_binding = 33,
                   decoration_descriptor_set = 34;
constexpr uint32_t storage_uniform_constant = 0, storage_uniform = 2, storage_storage_buffer = 12;
constexpr uint32_t dim_buffer = 5;

struct Id {
    uint32_t opcode = 0;
    std::vector<uint32_t> operands;  // the instruction's words after the opcode word, result id first for types
    std::string name;
    bool block = false, buffer_block = false, has_binding = false, has_set = false;
    uint32_t binding = 0, set = 0;
};

std::string literal_string(std::span<const uint32_t> words) {
    std::string s;
    for (uint32_t w : words)
        for (int b = 0; b < 4; ++b) {
            const char c = char((w >> (8 * b)) & 0xFF);
            if (c == 0) return s;
            s += c;
        }
    return s;
}

VkDescriptorType descriptor_type(const std::map<uint32_t, Id>& ids, uint32_t storage_class, uint32_t type_id,
                                 const std::string& variable) {
    const auto type = [&](uint32_t id) -> const Id& {
        auto it = ids.find(id);
        if (it == ids.end()) throw InterfaceError("SPIR-V: variable " + variable + " has an undefined type");
        return it->second;
    };
    const Id* t = &type(type_id);
    while (t->opcode == op_type_array || t->opcode == op_type_runtime_array) t = &type(t->operands.at(1));
    if (storage_class == storage_storage_buffer) return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (storage_class == storage_uniform && t->opcode == op_type_struct)
        return t->buffer_block ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    if (storage_class == storage_uniform_constant) {
        if (t->opcode == op_type_sampler) return VK_DESCRIPTOR_TYPE_SAMPLER;
        if (t->opcode == op_type_sampled_image) return VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
        if (t->opcode == op_type_image) {
            // OpTypeImage: result, sampled type, Dim, Depth, Arrayed, MS, Sampled (1: with a sampler, 2: storage), format.
            const bool buffer = t->operands.at(2) == dim_buffer, storage = t->operands.at(6) == 2;
            if (buffer) return storage ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            return storage ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
        }
    }
    throw InterfaceError("SPIR-V: variable " + variable + " is a descriptor of a kind shadelab does not bind");
}

std::string describe(uint32_t binding, const std::string& name) {
    return "binding " + std::to_string(binding) + (name.empty() ? "" : " (" + name + ")");
}

}  // namespace

const char* descriptor_type_name(VkDescriptorType type) {
    switch (type) {
        case VK_DESCRIPTOR_TYPE_SAMPLER: return "a sampler";
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return "a combined image sampler";
        case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE: return "a sampled image";
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "a storage image";
        case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "a uniform texel buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER: return "a storage texel buffer";
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "a uniform buffer";
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "a storage buffer";
        default: return "a descriptor of another type";
    }
}

std::vector<ShaderBinding> reflect_bindings(std::span<const uint32_t> spirv) {
    if (spirv.size() < 5 || spirv[0] != spirv_magic) throw InterfaceError("SPIR-V: not a SPIR-V module");
    std::map<uint32_t, Id> ids;
    std::vector<uint32_t> variables;
    for (size_t at = 5; at < spirv.size();) {
        const uint32_t count = spirv[at] >> 16, opcode = spirv[at] & 0xFFFF;
        if (count == 0 || at + count > spirv.size()) throw InterfaceError("SPIR-V: truncated instruction");
        const std::span<const uint32_t> ops = spirv.subspan(at + 1, count - 1);
        at += count;
        if (opcode == op_name && !ops.empty()) {
            ids[ops[0]].name = literal_string(ops.subspan(1));
        } else if (opcode == op_decorate && ops.size() >= 2) {
            Id& id = ids[ops[0]];
            if (ops[1] == decoration_block) id.block = true;
            if (ops[1] == decoration_buffer_block) id.buffer_block = true;
            if (ops[1] == decoration_binding && ops.size() >= 3) id.has_binding = true, id.binding = ops[2];
            if (ops[1] == decoration_descriptor_set && ops.size() >= 3) id.has_set = true, id.set = ops[2];
        } else if (opcode == op_type_image || opcode == op_type_sampler || opcode == op_type_sampled_image ||
                   opcode == op_type_array || opcode == op_type_runtime_array || opcode == op_type_struct ||
                   opcode == op_type_pointer) {
            if (ops.empty()) throw InterfaceError("SPIR-V: a type without a result id");
            Id& id = ids[ops[0]];
            id.opcode = opcode;
            id.operands.assign(ops.begin(), ops.end());
        } else if (opcode == op_variable && ops.size() >= 3) {
            Id& id = ids[ops[1]];
            id.opcode = opcode;
            id.operands.assign(ops.begin(), ops.end());
            variables.push_back(ops[1]);
        }
    }
    std::vector<ShaderBinding> out;
    for (uint32_t v : variables) {
        const Id& var = ids.at(v);
        if (!var.has_binding && !var.has_set) continue;  // not a descriptor (inputs, outputs, push constants)
        auto pointer = ids.find(var.operands[0]);
        if (pointer == ids.end() || pointer->second.opcode != op_type_pointer || pointer->second.operands.size() < 3)
            throw InterfaceError("SPIR-V: variable " + var.name + " is not a pointer");
        const uint32_t storage_class = var.operands[2], pointee = pointer->second.operands[2];
        // A nameless block (`uniform FrameBlock { ... };`) is named by its block type.
        std::string name = var.name;
        if (name.empty()) {
            auto it = ids.find(pointee);
            if (it != ids.end()) name = it->second.name;
        }
        out.push_back({var.set, var.binding, descriptor_type(ids, storage_class, pointee, name), name});
    }
    return out;
}

void check_interface(const std::string& pipeline, std::span<const std::span<const uint32_t>> stages,
                     std::span<const NamedBinding> layout) {
    const std::string who = "pipeline " + (pipeline.empty() ? std::string("(unnamed)") : pipeline) + ": ";
    std::map<uint32_t, ShaderBinding> shader;  // set 0's bindings, over every stage
    for (std::span<const uint32_t> stage : stages)
        for (ShaderBinding& b : reflect_bindings(stage)) {
            if (b.set != 0)
                throw InterfaceError(who + "the shader's " + describe(b.binding, b.name) + " is in set " +
                                     std::to_string(b.set) + "; shadelab pushes set 0 only");
            auto [it, added] = shader.emplace(b.binding, b);
            if (!added && it->second.type != b.type)
                throw InterfaceError(who + "the stages disagree on the type of " + describe(b.binding, b.name));
        }
    for (const NamedBinding& l : layout) {
        const uint32_t binding = l.binding.binding;
        auto it = shader.find(binding);
        if (it == shader.end())
            throw InterfaceError(who + describe(binding, l.name) + " is " + descriptor_type_name(l.binding.descriptorType) +
                                 " on the C++ side, but the shader has no binding " + std::to_string(binding));
        if (it->second.type != l.binding.descriptorType)
            throw InterfaceError(who + describe(binding, l.name) + " is " + descriptor_type_name(l.binding.descriptorType) +
                                 " on the C++ side, but " + descriptor_type_name(it->second.type) + " (" + it->second.name +
                                 ") in the shader");
        if (!l.name.empty() && l.name != it->second.name)
            throw InterfaceError(who + describe(binding, l.name) + " is " + it->second.name + " in the shader");
    }
    for (const auto& [binding, b] : shader) {
        const bool bound =
            std::any_of(layout.begin(), layout.end(), [&](const NamedBinding& l) { return l.binding.binding == binding; });
        if (!bound)
            throw InterfaceError(who + "the shader's " + describe(binding, b.name) + ", " + descriptor_type_name(b.type) +
                                 ", is missing on the C++ side");
    }
}

}  // namespace gpu
