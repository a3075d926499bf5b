// The barriers between passes, derived from what each pass and each consumer of its images says
// it needs (niagara's and Granite's frame owns them; no pass guesses what comes after it).
//
// Every Image and Buffer remembers where the commands recorded so far left it (ResourceState):
// the stages and accesses of its last write, the reads since, its layout. `hand_over` compares
// that with the next use and records only the barrier that use needs, all in one
// vkCmdPipelineBarrier2: a write or a layout change waits for every earlier access, a read waits
// for the last write only, and a read the last barrier already made visible needs none. The state
// is the order of recording, so command buffers must be submitted in the order they are recorded
// on one queue (shadelab has one queue; the viewer records each frame after the one before).
#pragma once

#include <cstddef>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/resources.h"

namespace gpu {

// How a pass or a consumer uses a resource: stages, accesses, and (images) the layout it needs.
struct Access {
    VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
    VkAccessFlags2 access = VK_ACCESS_2_NONE;
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;  // ignored for buffers
};

// The uses shadelab's passes and consumers have.
namespace use {
constexpr VkAccessFlags2 shader_read = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
constexpr VkAccessFlags2 shader_read_write = shader_read | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
constexpr VkPipelineStageFlags2 depth_stages =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;

constexpr Access compute_read{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, shader_read, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access compute_write{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                               VK_IMAGE_LAYOUT_GENERAL};
constexpr Access compute_read_write{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, shader_read_write, VK_IMAGE_LAYOUT_GENERAL};
// A buffer zeroed by vkCmdFillBuffer, then read and written by compute shaders (counters).
constexpr Access cleared_then_compute{VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                      VK_ACCESS_2_TRANSFER_WRITE_BIT | shader_read_write};
// The same, then read as the size of an indirect dispatch (vkCmdDispatchIndirect) as well.
constexpr Access cleared_then_compute_then_indirect{cleared_then_compute.stages | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                                                    cleared_then_compute.access | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT};
constexpr Access color_attachment_write{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
// Blending reads the attachment too.
constexpr Access color_attachment_blend{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                        VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                                        VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
constexpr Access depth_attachment{
    depth_stages, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
    VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL};
// The readback's vkCmdCopyImageToBuffer reads GENERAL images (no layout change after a compute pass).
constexpr Access copy_read{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_GENERAL};
constexpr Access copy_write{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
constexpr Access blit_read{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
constexpr Access host_read{VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT};
}  // namespace use

// One resource's next use. `discard`: the use overwrites all of it, so its old contents (and
// layout) need not be kept.
struct ImageUse {
    const Image* image;
    Access access;
    bool discard = false;
};
struct BufferUse {
    const Buffer* buffer;
    Access access;
};

// What one pass reads and writes, as it declares it.
struct PassUses {
    std::vector<ImageUse> images;
    std::vector<BufferUse> buffers;
};

// Records the barriers `images` and `buffers` need after what was recorded before them (one
// vkCmdPipelineBarrier2, none when nothing is needed) and notes the uses in their states.
// Returns the number of image and buffer barriers recorded.
size_t hand_over(VkCommandBuffer cmd, const std::vector<ImageUse>& images, const std::vector<BufferUse>& buffers = {});
inline size_t hand_over(VkCommandBuffer cmd, const PassUses& uses) { return hand_over(cmd, uses.images, uses.buffers); }

}  // namespace gpu
