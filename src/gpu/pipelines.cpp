#include "gpu/pipelines.h"

#include <algorithm>

#include "gpu/context.h"
#include "gpu/spirv_reflect.h"
#include "gpu/vk_check.h"

namespace gpu {
namespace {

using ShaderModule = Handle<VkShaderModule, vkDestroyShaderModule>;

ShaderModule create_shader_module(VkDevice device, std::span<const uint32_t> spirv) {
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = spirv.size_bytes();
    info.pCode = spirv.data();
    ShaderModule module;
    VK_CHECK(vkCreateShaderModule(device, &info, nullptr, module.replace(device)));
    return module;
}

// Specialisation constants with ids 0, 1, 2, ... in order, each a 32-bit value; `entries` backs `info`.
VkSpecializationInfo specialisation_info(std::span<const uint32_t> values, std::vector<VkSpecializationMapEntry>& entries) {
    entries.clear();
    for (uint32_t i = 0; i < values.size(); ++i) entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    return {uint32_t(entries.size()), entries.data(), values.size_bytes(), values.data()};
}

std::string binding_label(const Pipeline& p, size_t k) {
    const std::string name = k < p.binding_names.size() ? " (" + p.binding_names[k] + ")" : "";
    return "pipeline " + p.name + ": binding " + std::to_string(p.bindings[k].binding) + name;
}

struct Stage {
    VkShaderStageFlagBits stage;
    std::span<const uint32_t> spirv;
};

// The set layout and pipeline layout of `iface`, after checking its bindings against the stages'
// SPIR-V; bindings without stages get those whose SPIR-V declares them.
void create_layouts(const Context& ctx, const PipelineInterface& iface, std::initializer_list<Stage> stages, Pipeline& p) {
    std::vector<NamedBinding> named;
    for (size_t k = 0; k < iface.bindings.size(); ++k)
        named.push_back({iface.bindings[k], k < iface.binding_names.size() ? iface.binding_names[k] : ""});
    std::vector<std::span<const uint32_t>> spirv;
    for (const Stage& s : stages) spirv.push_back(s.spirv);
    check_interface(iface.name, spirv, named);

    p.name = iface.name;
    p.bindings = iface.bindings;
    p.binding_names = iface.binding_names;
    for (VkDescriptorSetLayoutBinding& b : p.bindings) {
        if (b.stageFlags) continue;
        for (const Stage& s : stages)
            for (const ShaderBinding& sb : reflect_bindings(s.spirv))
                if (sb.set == 0 && sb.binding == b.binding) b.stageFlags |= s.stage;
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
    set_info.bindingCount = uint32_t(p.bindings.size());
    set_info.pBindings = p.bindings.data();
    VK_CHECK(vkCreateDescriptorSetLayout(ctx.device, &set_info, nullptr, p.set_layout.replace(ctx.device)));

    VkPushConstantRange range{iface.push_constant_stages, 0, iface.push_constant_size};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = p.set_layout.ptr();
    layout_info.pushConstantRangeCount = iface.push_constant_size ? 1 : 0;
    layout_info.pPushConstantRanges = &range;
    VK_CHECK(vkCreatePipelineLayout(ctx.device, &layout_info, nullptr, p.layout.replace(ctx.device)));
}

bool fits(Descriptor::Kind kind, VkDescriptorType type) {
    switch (type) {
        case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
        case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return kind == Descriptor::Kind::buffer;
        case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return kind == Descriptor::Kind::image;
        case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return kind == Descriptor::Kind::texel_buffer;
        case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER: return kind == Descriptor::Kind::sampled_image;
        default: return false;
    }
}

}  // namespace

PipelineInterface pass_interface(std::string name, std::span<const Binding> table, uint32_t push_constant_size,
                                 VkShaderStageFlags push_constant_stages) {
    PipelineInterface iface;
    iface.name = std::move(name);
    for (uint32_t k = 0; k < table.size(); ++k) {
        iface.bindings.push_back({k, table[k].type, 1, 0, nullptr});
        iface.binding_names.emplace_back(table[k].name);
    }
    iface.push_constant_size = push_constant_size;
    iface.push_constant_stages = push_constant_stages;
    return iface;
}

Pipeline create_compute_pipeline(const Context& ctx, std::span<const uint32_t> spirv, const PipelineInterface& iface,
                                 std::span<const uint32_t> specialisation) {
    Pipeline p;
    create_layouts(ctx, iface, {{VK_SHADER_STAGE_COMPUTE_BIT, spirv}}, p);
    const ShaderModule module = create_shader_module(ctx.device, spirv);

    std::vector<VkSpecializationMapEntry> entries;
    const VkSpecializationInfo spec = specialisation_info(specialisation, entries);

    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = module;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = entries.empty() ? nullptr : &spec;
    info.layout = p.layout;
    VK_CHECK(vkCreateComputePipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, p.pipeline.replace(ctx.device)));
    return p;
}

Pipeline create_graphics_pipeline(const Context& ctx, const GraphicsPipelineDesc& desc, const PipelineInterface& iface) {
    Pipeline p;
    create_layouts(ctx, iface,
                   {{VK_SHADER_STAGE_VERTEX_BIT, desc.vertex_spirv}, {VK_SHADER_STAGE_FRAGMENT_BIT, desc.fragment_spirv}},
                   p);
    const ShaderModule vs = create_shader_module(ctx.device, desc.vertex_spirv),
                       fs = create_shader_module(ctx.device, desc.fragment_spirv);

    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs;
    stages[1].pName = "main";
    std::vector<VkSpecializationMapEntry> entries;
    const VkSpecializationInfo spec = specialisation_info(desc.specialisation, entries);
    if (!entries.empty()) stages[0].pSpecializationInfo = stages[1].pSpecializationInfo = &spec;

    VkVertexInputBindingDescription binding{0, desc.vertex_stride, VK_VERTEX_INPUT_RATE_VERTEX};
    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex_input.vertexBindingDescriptionCount = 1;
    vertex_input.pVertexBindingDescriptions = &binding;
    vertex_input.vertexAttributeDescriptionCount = uint32_t(desc.attributes.size());
    vertex_input.pVertexAttributeDescriptions = desc.attributes.data();

    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;

    // No back-face culling: a plane seen from below is still a surface; the model clamps n·l.
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;

    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;

    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = desc.depth_format != VK_FORMAT_UNDEFINED;
    depth.depthWriteEnable = depth.depthTestEnable && !desc.accumulate;
    depth.depthCompareOp = desc.accumulate ? VK_COMPARE_OP_EQUAL : VK_COMPARE_OP_LESS;

    std::vector<VkPipelineColorBlendAttachmentState> blend(desc.color_formats.size());
    for (auto& b : blend) {
        b.colorWriteMask =
            VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
        if (!desc.accumulate) continue;
        b.blendEnable = VK_TRUE;
        b.srcColorBlendFactor = b.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
        b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
        b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;  // coverage stays as the first draw wrote it
        b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    }
    VkPipelineColorBlendStateCreateInfo color_blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    color_blend.attachmentCount = uint32_t(blend.size());
    color_blend.pAttachments = blend.data();

    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = uint32_t(desc.color_formats.size());
    rendering.pColorAttachmentFormats = desc.color_formats.data();
    rendering.depthAttachmentFormat = desc.depth_format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &color_blend;
    info.pDynamicState = &dynamic;
    info.layout = p.layout;
    VK_CHECK(vkCreateGraphicsPipelines(ctx.device, VK_NULL_HANDLE, 1, &info, nullptr, p.pipeline.replace(ctx.device)));
    return p;
}

VkWriteDescriptorSet& DescriptorWrites::add(uint32_t binding, VkDescriptorType type) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = binding;
    w.descriptorCount = 1;
    w.descriptorType = type;
    return writes_.emplace_back(w);
}

DescriptorWrites& DescriptorWrites::uniform_buffer(uint32_t binding, VkBuffer buffer) {
    add(binding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER).pBufferInfo =
        &buffers_.emplace_back(VkDescriptorBufferInfo{buffer, 0, VK_WHOLE_SIZE});
    return *this;
}

DescriptorWrites& DescriptorWrites::storage_buffer(uint32_t binding, VkBuffer buffer, VkDeviceSize offset,
                                                   VkDeviceSize range) {
    add(binding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER).pBufferInfo =
        &buffers_.emplace_back(VkDescriptorBufferInfo{buffer, offset, range});
    return *this;
}

DescriptorWrites& DescriptorWrites::storage_image(uint32_t binding, VkImageView view) {
    add(binding, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE).pImageInfo =
        &images_.emplace_back(VkDescriptorImageInfo{VK_NULL_HANDLE, view, VK_IMAGE_LAYOUT_GENERAL});
    return *this;
}

DescriptorWrites& DescriptorWrites::texel_buffer(uint32_t binding, VkBufferView view) {
    add(binding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER).pTexelBufferView = &views_.emplace_back(view);
    return *this;
}

DescriptorWrites& DescriptorWrites::sampled_image(uint32_t binding, VkSampler sampler, VkImageView view) {
    add(binding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER).pImageInfo =
        &images_.emplace_back(VkDescriptorImageInfo{sampler, view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL});
    return *this;
}

DescriptorWrites descriptors_in_order(const Pipeline& pipeline, std::initializer_list<Descriptor> descriptors,
                                      uint32_t first) {
    DescriptorWrites writes;
    uint32_t binding = first;
    for (const Descriptor& d : descriptors) {
        const auto it = std::find_if(pipeline.bindings.begin(), pipeline.bindings.end(),
                                     [&](const VkDescriptorSetLayoutBinding& b) { return b.binding == binding; });
        if (it == pipeline.bindings.end())
            throw InterfaceError("pipeline " + pipeline.name + ": binding " + std::to_string(binding) +
                                 " is written, but its layout has no such binding");
        const size_t k = size_t(it - pipeline.bindings.begin());
        if (!fits(d.kind, it->descriptorType))
            throw InterfaceError(binding_label(pipeline, k) + " is " + descriptor_type_name(it->descriptorType) +
                                 "; the descriptor written to it is not");
        switch (it->descriptorType) {
            case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: writes.uniform_buffer(binding, d.buffer); break;
            case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: writes.storage_buffer(binding, d.buffer, d.offset, d.range); break;
            case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: writes.storage_image(binding, d.view); break;
            case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: writes.texel_buffer(binding, d.texel_view); break;
            default: writes.sampled_image(binding, d.sampler, d.view); break;
        }
        ++binding;
    }
    return writes;
}

void push_descriptors(const Context& ctx, VkCommandBuffer cmd, VkPipelineBindPoint bind_point, const Pipeline& pipeline,
                      const DescriptorWrites& writes) {
    const auto& w = writes.writes();
    for (const VkWriteDescriptorSet& write : w) {
        const auto it = std::find_if(pipeline.bindings.begin(), pipeline.bindings.end(),
                                     [&](const VkDescriptorSetLayoutBinding& b) { return b.binding == write.dstBinding; });
        if (it == pipeline.bindings.end() || it->descriptorType != write.descriptorType)
            throw InterfaceError(
                "pipeline " + pipeline.name + ": binding " + std::to_string(write.dstBinding) + " is written as " +
                descriptor_type_name(write.descriptorType) + ", but its layout has " +
                (it == pipeline.bindings.end() ? "no such binding" : descriptor_type_name(it->descriptorType)));
    }
    ctx.cmd_push_descriptor_set(cmd, bind_point, pipeline.layout, 0, uint32_t(w.size()), w.data());
}

}  // namespace gpu
