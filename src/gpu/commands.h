// Command recording and submission, image barriers (synchronization2) and timestamp queries.
#pragma once

#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/handle.h"

namespace gpu {

struct Context;

// One primary command buffer, reused: begin() resets it, submit_and_wait() blocks on a fence.
// shadelab renders offline, one frame at a time, so there is nothing to overlap.
struct CommandRunner {
    const Context* ctx = nullptr;
    Handle<VkCommandPool, vkDestroyCommandPool> pool;  // frees `cmd`
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    Handle<VkFence, vkDestroyFence> fence;

    explicit CommandRunner(const Context& ctx);

    VkCommandBuffer begin();
    void submit_and_wait();
};

// One image memory barrier. Stages and accesses are named by the caller: precise, never ALL_COMMANDS.
struct ImageTransition {
    VkImage image;
    VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
    VkPipelineStageFlags2 src_stage, dst_stage;
    VkAccessFlags2 src_access, dst_access;
    VkImageLayout old_layout, new_layout;
};
void transition_images(VkCommandBuffer cmd, const std::vector<ImageTransition>& transitions);

// A colour attachment of begin_rendering: cleared to `clear`, stored.
struct ColorTarget {
    VkImageView view;
    VkClearColorValue clear{};
};

// Begins dynamic rendering over all of `extent`: colour targets (COLOR_ATTACHMENT_OPTIMAL)
// cleared and stored, depth (DEPTH_ATTACHMENT_OPTIMAL) cleared to 1 and not stored; sets the
// viewport and scissor to match.
void begin_rendering(VkCommandBuffer cmd, VkExtent2D extent, const std::vector<ColorTarget>& colors, VkImageView depth);

// A buffer barrier covering the whole buffer.
void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

// Timestamp slots written at the boundaries of the passes of one frame.
struct TimestampQueries {
    VkDevice device = VK_NULL_HANDLE;
    Handle<VkQueryPool, vkDestroyQueryPool> pool;
    uint32_t capacity = 0;
    double period_ns = 1.0;
    uint64_t valid_mask = ~0ull;  // timestampValidBits may be fewer than 64

    TimestampQueries(const Context& ctx, uint32_t capacity);

    void reset(VkCommandBuffer cmd);
    void write(VkCommandBuffer cmd, VkPipelineStageFlags2 stage, uint32_t slot);
    // Milliseconds of slots 0..count-1 after slot 0; waits for the results.
    std::vector<double> read_ms(uint32_t count) const;
};

// What each pass between two consecutive timestamps took: stamps[k + 1] - stamps[k].
std::vector<double> intervals(const std::vector<double>& stamps_ms);

}  // namespace gpu
