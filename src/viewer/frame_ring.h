// The viewer's frames in flight: what each one owns (a command buffer, its fence, the semaphores of
// its swapchain image, timestamps, frame inputs), reused once its fence has signalled, and what it
// retired (views, scenes, buffers a later frame replaced), destroyed then. Waiting for a slot
// polls: a frame that holds the GPU for seconds does not hold the window's events with it.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/commands.h"
#include "gpu/resources.h"
#include "render/method.h"
#include "render/view.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace viewer {

struct FrameSlot {
    VkCommandPool pool = VK_NULL_HANDLE;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkSemaphore acquired = VK_NULL_HANDLE;
    std::unique_ptr<gpu::TimestampQueries> timestamps;
    std::unique_ptr<render::FrameInputs> inputs;
    VkExtent2D inputs_extent{};
    // The difference view renders deferred-naive too, with its own inputs and timestamps.
    std::unique_ptr<render::FrameInputs> truth_inputs;
    std::unique_ptr<gpu::TimestampQueries> truth_timestamps;
    std::unique_ptr<gpu::Buffer> log_luminance;  // the presentation's samples for the auto exposure
    // What the frame recorded, read back once its fence signals.
    bool pending = false;
    int number = 0;  // the viewer's frame number
    std::vector<std::string> passes;
    render::Method method = render::Method::deferred;
    VkExtent2D extent{};
    int view = VIEW_LIT;
    bool fp16 = false;  // the G-buffer precision used (fp32 where fp16 would not hold the positions)
    uint32_t lights = 0;
    double expected_ms = 0;  // how long the viewer expected the frame to take (0: no estimate)
    std::chrono::steady_clock::time_point submitted;
    // Retired when this slot last ran: destroyed once its fence signals again, by then every
    // frame that could use them has finished (a queue completes its submissions in order).
    std::vector<std::shared_ptr<void>> retired;
};

class FrameRing {
public:
    static constexpr int size = 2;  // the CPU records one frame while the GPU runs the other

    FrameRing(const gpu::Context& ctx, uint32_t timestamp_slots);
    ~FrameRing();  // after the device is idle
    FrameRing(const FrameRing&) = delete;
    FrameRing& operator=(const FrameRing&) = delete;

    FrameSlot& slot(int frame) { return slots_[frame % size]; }
    FrameSlot* begin() { return slots_; }
    FrameSlot* end() { return slots_ + size; }

    // Waits until `slot`'s frame is done. While it is not, `between()` runs every 20 ms (the
    // window's events, a progress line); when it returns false the wait ends there, and wait()
    // returns false, the frame still running.
    bool wait(const FrameSlot& slot, const std::function<bool()>& between);
    // Whether every frame is done within `seconds` (0: now).
    bool idle_within(double seconds);
    // The semaphore that presentation of swapchain image `image` waits on, one per image; remade
    // (after the device is idle) when the swapchain's image count changes.
    VkSemaphore rendered(uint32_t image, size_t image_count);

private:
    const gpu::Context& ctx_;
    FrameSlot slots_[size];
    std::vector<VkSemaphore> rendered_;
};

}  // namespace viewer
