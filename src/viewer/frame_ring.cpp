#include "viewer/frame_ring.h"

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace viewer {

FrameRing::FrameRing(const gpu::Context& ctx, uint32_t timestamp_slots) : ctx_(ctx) {
    for (FrameSlot& s : slots_) {
        VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
        pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pool.queueFamilyIndex = ctx_.queue_family;
        VK_CHECK(vkCreateCommandPool(ctx_.device, &pool, nullptr, &s.pool));
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = s.pool;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(ctx_.device, &alloc, &s.cmd));
        VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fence.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VK_CHECK(vkCreateFence(ctx_.device, &fence, nullptr, &s.fence));
        VkSemaphoreCreateInfo semaphore{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VK_CHECK(vkCreateSemaphore(ctx_.device, &semaphore, nullptr, &s.acquired));
        s.timestamps = std::make_unique<gpu::TimestampQueries>(ctx_, timestamp_slots);
        s.truth_timestamps = std::make_unique<gpu::TimestampQueries>(ctx_, timestamp_slots);
    }
}

FrameRing::~FrameRing() {
    for (FrameSlot& s : slots_) {
        s.retired.clear();
        s.inputs.reset();
        s.truth_inputs.reset();
        s.timestamps.reset();
        s.truth_timestamps.reset();
        s.log_luminance.reset();
        vkDestroySemaphore(ctx_.device, s.acquired, nullptr);
        vkDestroyFence(ctx_.device, s.fence, nullptr);
        vkDestroyCommandPool(ctx_.device, s.pool, nullptr);
    }
    for (VkSemaphore r : rendered_) vkDestroySemaphore(ctx_.device, r, nullptr);
}

bool FrameRing::wait(const FrameSlot& slot, const std::function<bool()>& between) {
    constexpr uint64_t poll_ns = 20'000'000;
    for (;;) {
        const VkResult r = vkWaitForFences(ctx_.device, 1, &slot.fence, VK_TRUE, poll_ns);
        if (r == VK_SUCCESS) return true;
        if (r != VK_TIMEOUT) VK_CHECK(r);
        if (!between()) return false;
    }
}

bool FrameRing::idle_within(double seconds) {
    VkFence fences[size];
    for (int i = 0; i < size; ++i) fences[i] = slots_[i].fence;
    const VkResult r = vkWaitForFences(ctx_.device, uint32_t(size), fences, VK_TRUE, uint64_t(seconds * 1e9));
    if (r == VK_TIMEOUT) return false;
    VK_CHECK(r);
    return true;
}

VkSemaphore FrameRing::rendered(uint32_t image, size_t image_count) {
    if (rendered_.size() != image_count) {
        VK_CHECK(vkDeviceWaitIdle(ctx_.device));
        for (VkSemaphore r : rendered_) vkDestroySemaphore(ctx_.device, r, nullptr);
        rendered_.assign(image_count, VK_NULL_HANDLE);
        VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        for (VkSemaphore& r : rendered_) VK_CHECK(vkCreateSemaphore(ctx_.device, &info, nullptr, &r));
    }
    return rendered_.at(image);
}

}  // namespace viewer
