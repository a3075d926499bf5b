// Where a frame's final images go once its passes are recorded: one interface, two targets.
//   render::ReadbackTarget  copies them to the host (render, bench, the tests)
//   viewer::SwapchainTarget tone-maps them into the window's swapchain image (view)
// The frame hands the target what its passes left (Renderer::record); the target asks
// gpu::hand_over for the state of what it reads, so no pass knows which target follows it.
#pragma once

#include <vulkan/vulkan.h>

namespace render {

struct ViewTargets;
struct FrameInputs;

// What a frame's passes left: targets.color() (null for `reference`), the G-buffer (deferred
// methods), the statistics in inputs.stats and the tile lists (lighting methods).
struct FrameOutput {
    const ViewTargets& targets;
    const FrameInputs& inputs;
};

class PresentationTarget {
public:
    virtual ~PresentationTarget() = default;
    // Records, into the frame's command buffer after its passes, what the target does with them.
    virtual void record(VkCommandBuffer cmd, const FrameOutput& frame) = 0;
};

}  // namespace render
