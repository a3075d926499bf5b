// The pipeline interface check: a pass's binding table against its shader's SPIR-V, at pipeline
// creation, and the descriptors pushed against the layout.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/pipelines.h"
#include "gpu/shader_library.h"
#include "gpu/spirv_reflect.h"
#include "gpu_test_support.h"
#include "shared.h"

namespace {

using test_support::gpu;

constexpr VkDescriptorType uniform = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                           texels = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
// shaders/cull_coarse.comp, as culling_pass.cpp binds it.
const std::vector<gpu::Binding> coarse = {
    {uniform, "FrameBlock"}, {storage, "Bounds"}, {texels, "lights"}, {storage, "CoarseCounts"}, {storage, "CoarseLights"}};

// The message of the InterfaceError that checking `table` against cull_coarse.comp throws ("" if none).
std::string check_message(const std::vector<gpu::Binding>& table) {
    const gpu::PipelineInterface iface = gpu::pass_interface("cull_coarse", table);
    std::vector<gpu::NamedBinding> named;
    for (size_t k = 0; k < iface.bindings.size(); ++k) named.push_back({iface.bindings[k], iface.binding_names[k]});
    const std::span<const uint32_t> stages[] = {gpu::shaders::cull_coarse_comp()};
    try {
        gpu::check_interface(iface.name, stages, named);
    } catch (const gpu::InterfaceError& e) {
        return e.what();
    }
    return "";
}

TEST(PipelineInterface, ReflectsTheLightingShadersBindings) {
    const std::vector<gpu::ShaderBinding> b = gpu::reflect_bindings(gpu::shaders::lighting_comp());
    const std::vector<VkDescriptorType> expected = {uniform,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    texels,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    storage,
                                                    texels,
                                                    storage,
                                                    texels,
                                                    texels,
                                                    VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
                                                    storage,
                                                    storage};
    ASSERT_EQ(b.size(), expected.size());
    for (const gpu::ShaderBinding& s : b) {
        EXPECT_EQ(s.set, 0u);
        ASSERT_LT(s.binding, expected.size());
        EXPECT_EQ(s.type, expected[s.binding]) << "binding " << s.binding << " (" << s.name << ")";
    }
    const std::vector<gpu::ShaderBinding> g = gpu::reflect_bindings(gpu::shaders::gbuffer_frag());
    ASSERT_EQ(g.size(), 1u);
    EXPECT_EQ(g[0].binding, 1u);
    EXPECT_EQ(g[0].type, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
    EXPECT_EQ(g[0].name, "albedo_texture");
}

TEST(PipelineInterface, TheTableTheCullingPassUsesMatches) { EXPECT_EQ(check_message(coarse), ""); }

TEST(PipelineInterface, FiresOnABindingTheShaderLacks) {
    std::vector<gpu::Binding> more = coarse;
    more.push_back({storage, "Extra"});
    EXPECT_EQ(
        check_message(more),
        "pipeline cull_coarse: binding 5 (Extra) is a storage buffer on the C++ side, but the shader has no binding 5");
}

TEST(PipelineInterface, FiresOnABindingTheCppSideMisses) {
    std::vector<gpu::Binding> fewer = coarse;
    fewer.pop_back();
    EXPECT_EQ(check_message(fewer),
              "pipeline cull_coarse: the shader's binding 4 (CoarseLights), a storage buffer, is missing on the C++ side");
}

TEST(PipelineInterface, FiresOnATypeOrNameThatDiffers) {
    std::vector<gpu::Binding> wrong = coarse;
    wrong[2].type = storage;
    EXPECT_EQ(check_message(wrong),
              "pipeline cull_coarse: binding 2 (lights) is a storage buffer on the C++ side, but a "
              "uniform texel buffer (lights) in the shader");
    std::vector<gpu::Binding> swapped = coarse;
    std::swap(swapped[3].name, swapped[4].name);  // same types: only the names tell
    EXPECT_EQ(check_message(swapped), "pipeline cull_coarse: binding 3 (CoarseLights) is CoarseCounts in the shader");
}

TEST(PipelineInterface, ReflectionRefusesWordsThatAreNotSpirv) {
    const std::vector<uint32_t> words = {1, 2, 3, 4, 5, 6};
    EXPECT_THROW(gpu::reflect_bindings(words), gpu::InterfaceError);
}

class PipelineInterfaceGpu : public test_support::GpuTest {};

// The check runs before any Vulkan object is made: a wrong table fails creation, naming the pass.
TEST_F(PipelineInterfaceGpu, PipelineCreationFailsLoudly) {
    std::vector<gpu::Binding> fewer = coarse;
    fewer.pop_back();
    try {
        gpu::create_compute_pipeline(*gpu().ctx, gpu::shaders::cull_coarse_comp(),
                                     gpu::pass_interface("cull_coarse", fewer));
        FAIL() << "no InterfaceError";
    } catch (const gpu::InterfaceError& e) {
        EXPECT_NE(std::string(e.what()).find("pipeline cull_coarse: the shader's binding 4 (CoarseLights)"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(PipelineInterfaceGpu, DescriptorsAreCheckedAgainstTheLayout) {
    const gpu::Pipeline p = gpu::create_compute_pipeline(
        *gpu().ctx, gpu::shaders::cull_coarse_comp(),
        gpu::pass_interface("cull_coarse", coarse, sizeof(shared::LightRange), VK_SHADER_STAGE_COMPUTE_BIT));
    const VkBuffer buffer = VK_NULL_HANDLE;
    const VkBufferView view = VK_NULL_HANDLE;
    EXPECT_NO_THROW(gpu::descriptors_in_order(p, {buffer, buffer, view, buffer, buffer}));
    try {
        gpu::descriptors_in_order(p, {buffer, buffer, buffer});
        FAIL() << "no InterfaceError";
    } catch (const gpu::InterfaceError& e) {
        EXPECT_STREQ(e.what(),
                     "pipeline cull_coarse: binding 2 (lights) is a uniform texel buffer; the descriptor written "
                     "to it is not");
    }
    EXPECT_THROW(gpu::descriptors_in_order(p, {buffer}, 5), gpu::InterfaceError);
}

}  // namespace
