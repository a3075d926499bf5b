// The light tree refitted on the GPU to lights that moved (shaders/light_tree_refit.comp): the
// topology the host built at upload is kept, and every node's box, colour, representative, ranges
// and moments are made again from the lights the light buffer holds now, level by level from the
// leaves, in double as the host's build sums. The deferred-tree method's light_tree_build pass.
#pragma once

#include <optional>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "render/light_buffer.h"
#include "render/light_tree.h"

namespace render {

class LightTreeRefitPass {
public:
    explicit LightTreeRefitPass(const gpu::Context& ctx) : ctx_(ctx) {}
    static gpu::PassUses uses(const LightTree& tree);
    // Expects uses(tree) handed over and tree.refittable; leaves the tree written. One dispatch a
    // level: log2(leaf_base) + 1 of them.
    void record(VkCommandBuffer cmd, const LightTree& tree, const LightBuffer& lights);

private:
    const gpu::Context& ctx_;
    std::optional<gpu::Pipeline> pipeline_;
};

}  // namespace render
