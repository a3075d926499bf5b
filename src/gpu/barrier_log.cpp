#include "gpu/barrier_log.h"

#include <stdexcept>

namespace gpu {
namespace {

thread_local BarrierLog* active_log = nullptr;

}  // namespace

void record_barrier(VkCommandBuffer cmd, const VkDependencyInfo& dependency) {
    vkCmdPipelineBarrier2(cmd, &dependency);
    if (!active_log) return;
    for (uint32_t i = 0; i < dependency.imageMemoryBarrierCount; ++i) {
        const VkImageMemoryBarrier2& b = dependency.pImageMemoryBarriers[i];
        active_log->barriers_.push_back({true, b.srcStageMask, b.dstStageMask, b.srcAccessMask, b.dstAccessMask});
    }
    for (uint32_t i = 0; i < dependency.bufferMemoryBarrierCount; ++i) {
        const VkBufferMemoryBarrier2& b = dependency.pBufferMemoryBarriers[i];
        active_log->barriers_.push_back({false, b.srcStageMask, b.dstStageMask, b.srcAccessMask, b.dstAccessMask});
    }
}

BarrierLog::BarrierLog() {
    if (active_log) throw std::logic_error("one BarrierLog at a time");
    active_log = this;
}

BarrierLog::~BarrierLog() { active_log = nullptr; }

}  // namespace gpu
