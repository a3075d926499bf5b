#include "render/light_cut_pass.h"

#include "gpu/commands.h"
#include "gpu/shader_library.h"
#include "render/compute_step.h"
#include "shared.h"

namespace render {

gpu::PassUses LightCutPass::uses(const GBuffer& g, const TileLists& l) {
    gpu::PassUses uses;
    for (const gpu::Image* image : g.color_images()) uses.images.push_back({image, gpu::use::compute_read});
    uses.buffers = {{&l.surfaces, gpu::use::compute_read_write},
                    {&l.lists, gpu::use::compute_read_write},
                    {&l.pool, gpu::use::compute_read_write},
                    {&l.pool_used, gpu::use::cleared_then_compute}};
    return uses;
}

const gpu::Pipeline& LightCutPass::surface_pipeline(GBufferPrecision precision) {
    auto it = surface_pipelines_.find(precision);
    if (it != surface_pipelines_.end()) return it->second;
    const auto spirv =
        precision == GBufferPrecision::fp32 ? gpu::shaders::tile_surface_comp() : gpu::shaders::tile_surface_fp16_comp();
    const VkDescriptorType image = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
    return surface_pipelines_
        .emplace(precision, create_compute_step(ctx_, spirv,
                                                {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, image, image, image, image,
                                                 VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER},
                                                sizeof(shared::TreeCut)))
        .first->second;
}

void LightCutPass::record(VkCommandBuffer cmd, const GBuffer& g, const LightTree& tree, const LightBuffer& lights,
                          const gpu::Buffer& frame_params, const TileLists& l) {
    if (!cut_pipeline_)
        cut_pipeline_ = create_compute_step(ctx_, gpu::shaders::light_cut_comp(),
                                            {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                             VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                             VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                             VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER},
                                            sizeof(shared::TreeCut));
    // The pool is handed out from zero each frame.
    vkCmdFillBuffer(cmd, l.pool_used.buffer, 0, VK_WHOLE_SIZE, 0);
    gpu::buffer_barrier(cmd, l.pool_used.buffer, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);

    const auto bind = [&](const gpu::Pipeline& pipeline, const gpu::DescriptorWrites& writes) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline, writes);
    };
    gpu::DescriptorWrites surfaces;
    surfaces.uniform_buffer(0, frame_params.buffer)
        .storage_image(1, g.position.view)
        .storage_image(2, g.normal.view)
        .storage_image(3, g.albedo.view)
        .storage_image(4, g.specular.view)
        .storage_buffer(5, l.surfaces.buffer)
        .texel_buffer(6, tree.view.view);
    const shared::TreeCut push{{tree.leaf_base, tree.lights, lights.count, 0u}};
    const gpu::Pipeline& surface = surface_pipeline(g.precision);
    bind(surface, surfaces);
    vkCmdPushConstants(cmd, surface.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, groups(l.tiles.width, CULL_GROUP), groups(l.tiles.height, CULL_GROUP), 1);
    written_for_compute(cmd, {&l.surfaces});

    gpu::DescriptorWrites cut;
    cut.uniform_buffer(0, frame_params.buffer)
        .storage_buffer(1, l.surfaces.buffer)
        .texel_buffer(2, tree.view.view)
        .texel_buffer(3, lights.view.view)
        .storage_buffer(4, l.lists.buffer)
        .storage_buffer(5, l.pool.buffer)
        .storage_buffer(6, l.pool_used.buffer);
    bind(*cut_pipeline_, cut);
    vkCmdPushConstants(cmd, cut_pipeline_->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, groups(l.tiles.width, CULL_GROUP), groups(l.tiles.height, CULL_GROUP), 1);
}

}  // namespace render
