#include "render/lighting_pass.h"

#include <vector>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "render/culling_pass.h"

namespace render {

gpu::Image create_lighting_output(const gpu::Context& ctx, VkExtent2D extent) {
    return gpu::create_image(ctx, extent, lighting_output_format,
                             VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
}

gpu::PassUses LightingPass::uses(const GBuffer& g, const TileLists& lists, const gpu::Buffer& stats,
                                 const gpu::Image& output) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::compute_read});
    uses.images.push_back({&output, gpu::use::compute_read_write, true});  // the first light range overwrites it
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
    gpu::PipelineInterface iface;
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    iface.bindings = {{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, cs, nullptr},
                      {1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {2, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {3, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {4, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {5, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, cs, nullptr},
                      {6, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, cs, nullptr},
                      {7, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr},
                      {8, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, cs, nullptr},
                      {9, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, nullptr},
                      {10, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 1, cs, nullptr}};
    iface.push_constant_size = sizeof(shared::LightRange);
    iface.push_constant_stages = cs;
    const auto spirv = precision == GBufferPrecision::fp32 ? gpu::shaders::lighting_comp() : gpu::shaders::lighting_fp16_comp();
    return pipelines_.emplace(key, gpu::create_compute_pipeline(ctx_, spirv, iface, spec)).first->second;
}

void LightingPass::record(VkCommandBuffer cmd, const Specialisation& spec, const GBuffer& g, const LightBuffer& lights,
                          const gpu::Buffer& frame_params, const TileLists& lists, const gpu::Buffer& stats,
                          const gpu::Image& output) {
    // The counters accumulate with atomics: zeroed first.
    vkCmdFillBuffer(cmd, stats.buffer, 0, VK_WHOLE_SIZE, 0);
    gpu::buffer_barrier(cmd, stats.buffer, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

    gpu::DescriptorWrites writes;
    writes.uniform_buffer(0, frame_params.buffer)
        .storage_image(1, g.position.view)
        .storage_image(2, g.normal.view)
        .storage_image(3, g.albedo.view)
        .storage_image(4, g.specular.view)
        .texel_buffer(5, lights.view.view)
        .storage_image(6, output.view)
        .storage_buffer(7, lists.lists.buffer)
        .texel_buffer(8, lists.pool_view.view)
        .storage_buffer(9, stats.buffer)
        .texel_buffer(10, lists.coarse_index_view.view);
    const gpu::Pipeline& p = pipeline(spec, g.precision);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p, writes);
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
        vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(shared::LightRange), &ranges[r]);
        vkCmdDispatch(cmd, tiles.width, tiles.height, 1);
    }

}

}  // namespace render
