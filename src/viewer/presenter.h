// The viewer's presentation pass: a compute dispatch that turns a method's radiance (tone-mapped
// as color.png is), a G-buffer channel or the lighting statistics into an RGBA8 picture, then a
// blit of that picture to the swapchain image (scaled up while the view renders at a reduced size).
#pragma once

#include <map>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/view.h"

namespace viewer {

struct PresentSettings {
    int view = VIEW_LIT;  // VIEW_*
    double exposure = 1.0;
    double heat_top = 64.0;       // evaluations per pixel at the top of the heat map
    double position_scale = 1.0;  // 1 / the scene's size, for the position view
    double max_shininess = 1.0;
};

class Presenter {
public:
    explicit Presenter(const gpu::Context& ctx);

    // An RGBA8 picture of `extent`.
    struct Picture {
        gpu::Image image;
    };
    Picture create_picture(VkExtent2D extent) const;
    // The log luminance the auto exposure reads, one pixel of each 4x4 block: samples(width) x
    // samples(height) floats, 3e38 where no surface. One per frame in flight: the host reads it.
    static uint32_t samples(uint32_t pixels) { return (pixels + 3) / 4; }
    gpu::Buffer create_log_luminance(VkExtent2D extent) const;

    // Records the picture of `targets` (left by Renderer::record; what it reads is handed over
    // by gpu::hand_over, from wherever the passes left it) and its blit to `swapchain_image`,
    // which ends in TRANSFER_DST_OPTIMAL (the overlay draws next); `stats` and `log_luminance`
    // are handed over to the host. `swapchain_image` starts in any
    // layout: its acquire semaphore is waited on at the blit stage. `truth`: deferred-naive's
    // targets of the same frame, for VIEW_DIFFERENCE (else null).
    void record(VkCommandBuffer cmd, const render::ViewTargets& targets, const render::ViewTargets* truth,
                const gpu::Buffer& stats, const PresentSettings& settings, const Picture& picture,
                const gpu::Buffer& log_luminance, VkImage swapchain_image, VkExtent2D swapchain_extent);

    // Whether `view` can be shown for `method` (G-buffer views need a G-buffer, statistics the lighting pass).
    static bool shows(int view, render::Method method);

private:
    const gpu::Context& ctx_;
    gpu::Image no_error_bound_;  // bound where a method has no error bound image (never read)
    gpu::Pipeline lit_, statistics_;
    std::map<render::GBufferPrecision, gpu::Pipeline> gbuffer_;
};

}  // namespace viewer
