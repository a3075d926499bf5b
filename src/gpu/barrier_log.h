// Every pipeline barrier the renderer records goes through record_barrier, which a test can watch
// (BarrierLog): the synchronization validation layer here misses a storage image that successive
// dispatches read and write through push descriptors (the light ranges' output; it does report a
// storage buffer's hazard), and lavapipe runs one dispatch after another, so such a missing barrier
// shows in no image either (tests/README.md). The log lets a test count the barriers a frame
// records instead.
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

namespace gpu {

// vkCmdPipelineBarrier2, and an entry per image and buffer barrier in the BarrierLog alive, if any.
void record_barrier(VkCommandBuffer cmd, const VkDependencyInfo& dependency);

struct LoggedBarrier {
    bool image;  // else a buffer barrier
    VkPipelineStageFlags2 src_stage, dst_stage;
    VkAccessFlags2 src_access, dst_access;
};

// While one is alive (one at a time, on the thread that records), the barriers recorded, in order.
class BarrierLog {
public:
    BarrierLog();
    ~BarrierLog();
    BarrierLog(const BarrierLog&) = delete;
    BarrierLog& operator=(const BarrierLog&) = delete;
    const std::vector<LoggedBarrier>& barriers() const { return barriers_; }

private:
    friend void record_barrier(VkCommandBuffer, const VkDependencyInfo&);
    std::vector<LoggedBarrier> barriers_;
};

}  // namespace gpu
