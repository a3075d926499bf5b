#include "render/lighting_pass.h"

#include <vector>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "render/compute_step.h"
#include "render/culling_pass.h"
#include "render/light_tree.h"

namespace render {
namespace {

// shaders/lighting.comp's bindings, in binding order.
using namespace gpu::binding;
constexpr gpu::Binding lighting_bindings[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "FrameBlock"},
                                              {image, "g_position"},
                                              {image, "g_normal"},
                                              {image, "g_albedo"},
                                              {image, "g_specular"},
                                              {texels, "lights"},
                                              {image, "out_color"},
                                              {storage, "Lists"},
                                              {texels, "pool"},
                                              {storage, "Stats"},
                                              {texels, "coarse_light"},
                                              {texels, "nodes"},
                                              {image, "out_error_bound"}};

}  // namespace

gpu::Image create_lighting_output(const gpu::Context& ctx, VkExtent2D extent) {
    return gpu::create_image(ctx, extent, lighting_output_format,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

gpu::Image create_error_bound_image(const gpu::Context& ctx, VkExtent2D extent) {
    return gpu::create_image(ctx, extent, error_bound_format, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

gpu::PassUses LightingPass::uses(const GBuffer& g, const TileLists& lists, const gpu::Buffer& stats,
                                 const gpu::Image& output, const gpu::Image& error_bound) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::compute_read});
    uses.images.push_back({&output, gpu::use::compute_read_write, true});  // the first light range overwrites it
    uses.images.push_back({&error_bound, gpu::use::compute_read_write, true});
    // The all-lights method binds the lists but never writes or reads them: no barrier follows.
    for (const gpu::Buffer* b : {&lists.lists, &lists.pool, &lists.coarse_indices})
        uses.buffers.push_back({b, gpu::use::compute_read});
    uses.buffers.push_back({&stats, gpu::use::cleared_then_compute});
    return uses;
}

const gpu::Pipeline& LightingPass::pipeline(const Specialisation& spec, GBufferPrecision precision) {
    const auto key = std::pair(spec, precision);
    auto it = pipelines_.find(key);
    if (it != pipelines_.end()) return it->second;
    const gpu::PipelineInterface iface =
        gpu::pass_interface("lighting", lighting_bindings, sizeof(shared::LightingStep), VK_SHADER_STAGE_COMPUTE_BIT);
    const auto spirv =
        precision == GBufferPrecision::fp32 ? gpu::shaders::lighting_comp() : gpu::shaders::lighting_fp16_comp();
    return pipelines_.emplace(key, gpu::create_compute_pipeline(ctx_, spirv, iface, spec)).first->second;
}

void LightingPass::record(VkCommandBuffer cmd, const Specialisation& spec, const GBuffer& g, const LightBuffer& lights,
                          const gpu::Buffer& frame_params, const TileLists& lists, const LightTree* tree,
                          const gpu::Buffer& stats, const gpu::Image& output, const gpu::Image& error_bound) {
    zero_for_compute(cmd, stats);  // the counters accumulate with atomics

    const gpu::Pipeline& p = pipeline(spec, g.precision);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p,
                          gpu::descriptors_in_order(p, {frame_params.buffer, g.position.view, g.normal.view, g.albedo.view,
                                                        g.specular.view, lights.view.view, output.view, lists.lists.buffer,
                                                        lists.pool_view.view, stats.buffer, lists.coarse_index_view.view,
                                                        // without a tree no pixel walks one: any texels will do
                                                        tree ? tree->view.view : lights.view.view, error_bound.view}));
    const VkExtent2D tiles = tile_grid(output.extent);
    // No list is longer than the light count: that many entries, a bounded range per dispatch,
    // each adding to the sum the one before left in `output`.
    const std::vector<shared::LightRange> ranges = light_ranges(lights.count);
    for (size_t r = 0; r < ranges.size(); ++r) {
        if (r > 0)
            gpu::transition_images(cmd, {{output.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                          VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                          VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL}});
        const shared::LightingStep step{
            ranges[r], {tree ? glm::uvec4(tree->leaf_base, tree->lights, lights.count, 0u) : glm::uvec4(0u)}};
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof step, &step);
        vkCmdDispatch(cmd, tiles.width, tiles.height, 1);
    }
}

}  // namespace render
