#include "render/light_tree_refit_pass.h"

#include <stdexcept>

#include "gpu/shader_library.h"
#include "render/compute_step.h"
#include "shared.h"

namespace render {
namespace {

using namespace gpu::binding;
constexpr gpu::Binding refit_bindings[] = {
    {texels, "lights"}, {storage, "LeafLights"}, {storage, "TreeNodes"}, {storage, "TreeSpreads"}, {storage, "Moments"}};

}  // namespace

gpu::PassUses LightTreeRefitPass::uses(const LightTree& tree) {
    gpu::PassUses uses;
    uses.buffers = {{&tree.buffer, gpu::use::compute_read_write}, {&tree.moments, gpu::use::compute_read_write}};
    return uses;
}

void LightTreeRefitPass::record(VkCommandBuffer cmd, const LightTree& tree, const LightBuffer& lights) {
    if (!tree.refittable) throw std::logic_error("LightTreeRefitPass: a tree the device cannot refit");
    if (!pipeline_)
        pipeline_ = create_compute_step(ctx_, "light_tree_refit", gpu::shaders::light_tree_refit_comp(), refit_bindings,
                                        sizeof(shared::TreeRefitLevel));
    const VkDeviceSize node_bytes = 2 * VkDeviceSize(tree.leaf_base) * sizeof(shared::GpuTreeNode);
    const VkDeviceSize spread_bytes = VkDeviceSize(tree.leaf_base) * sizeof(shared::GpuNodeSpread);
    bind_compute_step(ctx_, cmd, *pipeline_,
                      {lights.view.view,
                       tree.leaf_lights.buffer,
                       {tree.buffer.buffer, 0, node_bytes},
                       {tree.buffer.buffer, node_bytes, spread_bytes},
                       tree.moments.buffer});
    for (uint32_t height = 0; (tree.leaf_base >> height) >= 1; ++height) {
        const uint32_t nodes = tree.leaf_base >> height;
        if (height > 0) written_for_compute(cmd, {&tree.buffer, &tree.moments});  // the level below
        const shared::TreeRefitLevel push{tree.leaf_base, nodes, nodes, height};
        vkCmdPushConstants(cmd, pipeline_->layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(cmd, groups(nodes, TREE_REFIT_GROUP), 1, 1);
    }
}

}  // namespace render
