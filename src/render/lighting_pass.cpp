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
                                              {image, "out_error_bound"},
                                              {storage, "Continuing"},
                                              {storage, "Continued"}};

}  // namespace

gpu::Image create_lighting_output(const gpu::Context& ctx, VkExtent2D extent) {
    return gpu::create_image(ctx, extent, lighting_output_format,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

gpu::Image create_error_bound_image(const gpu::Context& ctx, VkExtent2D extent) {
    return gpu::create_image(ctx, extent, error_bound_format, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

ContinuationBuffers create_tile_continuation(const gpu::Context& ctx, VkExtent2D extent) {
    const VkExtent2D tiles = tile_grid(extent);
    return {gpu::create_buffer(
                ctx, sizeof(shared::TileContinuation) + sizeof(uint32_t) * VkDeviceSize(tiles.width) * tiles.height,
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                gpu::BufferMemory::gpu_only),
            gpu::create_buffer(ctx, sizeof(shared::TileContinuation), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                               gpu::BufferMemory::gpu_only)};
}

gpu::PassUses LightingPass::uses(const GBuffer& g, const TileLists& lists, const gpu::Buffer& stats,
                                 const ContinuationBuffers& continued, const gpu::Image& output,
                                 const gpu::Image& error_bound) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::compute_read});
    uses.images.push_back({&output, gpu::use::compute_read_write, true});  // the first light range overwrites it
    uses.images.push_back({&error_bound, gpu::use::compute_read_write, true});
    // The all-lights method binds the lists but never writes or reads them: no barrier follows.
    for (const gpu::Buffer* b : {&lists.lists, &lists.pool, &lists.coarse_indices})
        uses.buffers.push_back({b, gpu::use::compute_read});
    uses.buffers.push_back({&stats, gpu::use::cleared_then_compute});
    uses.buffers.push_back({&continued.tiles, gpu::use::cleared_then_compute_then_indirect});
    uses.buffers.push_back({&continued.spare, gpu::use::compute_write});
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
                          const gpu::Buffer& stats, const ContinuationBuffers& continued, const gpu::Image& output,
                          const gpu::Image& error_bound) {
    zero_for_compute(cmd, stats);  // the counters accumulate with atomics
    // No list is longer than the light count: that many entries, a bounded range per dispatch,
    // each adding to the sum the one before left in `output`. With tile lists, the first range
    // lists the tiles that go on (TileContinuation) and the later ones shade those alone.
    const std::vector<shared::LightRange> ranges = light_ranges(lights.count);
    const bool continue_listed = spec[SPEC_TILED] != 0 && ranges.size() > 1;
    if (continue_listed) {
        // (0, 1, 1): no tile listed yet, as a VkDispatchIndirectCommand.
        vkCmdFillBuffer(cmd, continued.tiles.buffer, 0, sizeof(uint32_t), 0u);
        vkCmdFillBuffer(cmd, continued.tiles.buffer, sizeof(uint32_t), 2 * sizeof(uint32_t), 1u);
        gpu::buffer_barrier(cmd, continued.tiles.buffer, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                            VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                            VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
    }

    const gpu::Pipeline& p = pipeline(spec, g.precision);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    // `continuing`: what the shader's Continuing binding writes to (lighting.comp).
    const auto bind = [&](const gpu::Buffer& continuing) {
        gpu::push_descriptors(
            ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p,
            gpu::descriptors_in_order(
                p,
                {frame_params.buffer, g.position.view, g.normal.view, g.albedo.view, g.specular.view, lights.view.view,
                 output.view, lists.lists.buffer, lists.pool_view.view, stats.buffer, lists.coarse_index_view.view,
                 // without a tree no pixel walks one: any texels will do
                 tree ? tree->view.view : lights.view.view, error_bound.view, continuing.buffer, continued.tiles.buffer}));
    };
    bind(continued.tiles);
    const VkExtent2D tiles = tile_grid(output.extent);
    for (size_t r = 0; r < ranges.size(); ++r) {
        if (r > 0)
            gpu::transition_images(cmd, {{output.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                          VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                          VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_GENERAL}});
        const bool listed = continue_listed && r > 0;
        if (r == 1) {  // the first range's list, read as the dispatch's size and its tiles
            gpu::buffer_barrier(cmd, continued.tiles.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
            bind(continued.spare);
        } else if (r > 1) {  // nothing is written there, but each dispatch counts as writing it
            gpu::buffer_barrier(cmd, continued.spare.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        }
        const shared::LightingStep step{
            ranges[r],
            tree ? shared::TreeCut{tree->leaf_base, tree->lights, lights.count, tree->oriented ? 1u : 0u}
                 : shared::TreeCut{},
            glm::uvec4(listed ? 1u : 0u, 0u, 0u, 0u)};
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof step, &step);
        if (listed)
            vkCmdDispatchIndirect(cmd, continued.tiles.buffer, 0);
        else
            vkCmdDispatch(cmd, tiles.width, tiles.height, 1);
    }
}

}  // namespace render
