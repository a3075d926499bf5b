#include "gpu/commands.h"

#include "gpu/barrier_log.h"
#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace gpu {

CommandRunner::CommandRunner(const Context& context) : ctx(&context) {
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = ctx->queue_family;
    VK_CHECK(vkCreateCommandPool(ctx->device, &pool_info, nullptr, pool.replace(ctx->device)));
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = pool;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VK_CHECK(vkAllocateCommandBuffers(ctx->device, &alloc, &cmd));
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VK_CHECK(vkCreateFence(ctx->device, &fence_info, nullptr, fence.replace(ctx->device)));
}

VkCommandBuffer CommandRunner::begin() {
    VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &info));
    return cmd;
}

void CommandRunner::submit_and_wait() {
    VK_CHECK(vkEndCommandBuffer(cmd));
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    VK_CHECK(vkQueueSubmit2(ctx->queue, 1, &submit, fence));
    VK_CHECK(vkWaitForFences(ctx->device, 1, fence.ptr(), VK_TRUE, UINT64_MAX));
    VK_CHECK(vkResetFences(ctx->device, 1, fence.ptr()));
}

void transition_images(VkCommandBuffer cmd, const std::vector<ImageTransition>& transitions) {
    std::vector<VkImageMemoryBarrier2> barriers;
    barriers.reserve(transitions.size());
    for (const ImageTransition& t : transitions) {
        VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
        b.srcStageMask = t.src_stage;
        b.srcAccessMask = t.src_access;
        b.dstStageMask = t.dst_stage;
        b.dstAccessMask = t.dst_access;
        b.oldLayout = t.old_layout;
        b.newLayout = t.new_layout;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = t.image;
        b.subresourceRange = {t.aspect, 0, 1, 0, 1};
        barriers.push_back(b);
    }
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = uint32_t(barriers.size());
    dep.pImageMemoryBarriers = barriers.data();
    record_barrier(cmd, dep);
}

void begin_rendering(VkCommandBuffer cmd, VkExtent2D extent, const std::vector<ColorTarget>& colors, VkImageView depth) {
    std::vector<VkRenderingAttachmentInfo> attachments;
    for (const ColorTarget& c : colors) {
        VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        a.imageView = c.view;
        a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        a.clearValue.color = c.clear;
        attachments.push_back(a);
    }
    VkRenderingAttachmentInfo depth_attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth_attachment.imageView = depth;
    depth_attachment.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth_attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth_attachment.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;  // only the depth test needs it
    depth_attachment.clearValue.depthStencil = {1.0f, 0};

    VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
    rendering.renderArea = {{0, 0}, extent};
    rendering.layerCount = 1;
    rendering.colorAttachmentCount = uint32_t(attachments.size());
    rendering.pColorAttachments = attachments.data();
    rendering.pDepthAttachment = &depth_attachment;
    vkCmdBeginRendering(cmd, &rendering);

    const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
    const VkRect2D scissor{{0, 0}, extent};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void buffer_barrier(VkCommandBuffer cmd, VkBuffer buffer, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
    VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
    b.srcStageMask = src_stage;
    b.srcAccessMask = src_access;
    b.dstStageMask = dst_stage;
    b.dstAccessMask = dst_access;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = buffer;
    b.size = VK_WHOLE_SIZE;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.bufferMemoryBarrierCount = 1;
    dep.pBufferMemoryBarriers = &b;
    record_barrier(cmd, dep);
}

TimestampQueries::TimestampQueries(const Context& ctx, uint32_t count) : device(ctx.device), capacity(count) {
    period_ns = ctx.properties.limits.timestampPeriod;
    uint32_t family_count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device, &family_count, nullptr);
    std::vector<VkQueueFamilyProperties> families(family_count);
    vkGetPhysicalDeviceQueueFamilyProperties(ctx.physical_device, &family_count, families.data());
    const uint32_t bits = families[ctx.queue_family].timestampValidBits;
    valid_mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);

    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = capacity;
    VK_CHECK(vkCreateQueryPool(device, &info, nullptr, pool.replace(device)));
}

void TimestampQueries::reset(VkCommandBuffer cmd) { vkCmdResetQueryPool(cmd, pool, 0, capacity); }

void TimestampQueries::write(VkCommandBuffer cmd, VkPipelineStageFlags2 stage, uint32_t slot) {
    vkCmdWriteTimestamp2(cmd, stage, pool, slot);
}

std::vector<double> intervals(const std::vector<double>& stamps_ms) {
    std::vector<double> out;
    for (size_t k = 1; k < stamps_ms.size(); ++k) out.push_back(stamps_ms[k] - stamps_ms[k - 1]);
    return out;
}

std::vector<double> TimestampQueries::read_ms(uint32_t count) const {
    std::vector<uint64_t> ticks(count);
    VK_CHECK(vkGetQueryPoolResults(device, pool, 0, count, ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    std::vector<double> ms(count);
    for (uint32_t k = 0; k < count; ++k) ms[k] = double((ticks[k] - ticks[0]) & valid_mask) * period_ns * 1e-6;
    return ms;
}

}  // namespace gpu
