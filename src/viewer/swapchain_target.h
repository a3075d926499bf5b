// The window's presentation target: the frame's images, tone-mapped (or a G-buffer view or a
// heat map) by the presentation pass into a picture, blitted to the acquired swapchain image.
// One per frame: it holds that frame's image, settings and picture.
#pragma once

#include <vulkan/vulkan.h>

#include "render/presentation_target.h"
#include "viewer/presenter.h"

namespace viewer {

class SwapchainTarget : public render::PresentationTarget {
public:
    // `truth`: deferred-naive's targets of the same frame, for VIEW_DIFFERENCE (else null).
    SwapchainTarget(Presenter& presenter, const PresentSettings& settings, const Presenter::Picture& picture,
                    const gpu::Buffer& log_luminance, const render::ViewTargets* truth, VkImage swapchain_image,
                    VkExtent2D swapchain_extent)
        : presenter_(presenter),
          settings_(settings),
          picture_(picture),
          log_luminance_(log_luminance),
          truth_(truth),
          image_(swapchain_image),
          extent_(swapchain_extent) {}

    // Leaves the swapchain image in TRANSFER_DST_OPTIMAL, written (the overlay draws next).
    void record(VkCommandBuffer cmd, const render::FrameOutput& frame) override {
        presenter_.record(cmd, frame.targets, truth_, frame.inputs.stats, settings_, picture_, log_luminance_, image_,
                          extent_);
    }

private:
    Presenter& presenter_;
    PresentSettings settings_;
    const Presenter::Picture& picture_;
    const gpu::Buffer& log_luminance_;
    const render::ViewTargets* truth_;
    VkImage image_;
    VkExtent2D extent_;
};

}  // namespace viewer
