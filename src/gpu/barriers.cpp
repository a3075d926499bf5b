#include "gpu/barriers.h"

#include "gpu/barrier_log.h"
#include "gpu/resources.h"

namespace gpu {
namespace {

constexpr VkAccessFlags2 write_access_bits =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT |
    VK_ACCESS_2_MEMORY_WRITE_BIT;

struct Dependency {
    VkPipelineStageFlags2 src_stages, dst_stages;
    VkAccessFlags2 src_access, dst_access;
    VkImageLayout old_layout, new_layout;
};

// The dependency `next` needs after `s`, if any; updates `s` to after it. `layout` is the layout
// `next` needs (UNDEFINED for a buffer: buffers have none).
bool next_use(ResourceState& s, const Access& next, VkImageLayout layout, bool discard, Dependency& d) {
    const bool writes = (next.access & write_access_bits) != 0;
    const bool layout_change = layout != VK_IMAGE_LAYOUT_UNDEFINED && (discard || layout != s.layout);
    if (!writes && !layout_change) {
        // A read: it waits for the last write, unless a barrier already made that visible to it.
        const bool visible = (next.stages & ~s.visible_stages) == 0 && (next.access & ~s.visible_access) == 0;
        s.read_stages |= next.stages;
        if (visible || s.write_stages == VK_PIPELINE_STAGE_2_NONE) return false;
        d = {s.write_stages, next.stages, s.write_access, next.access, s.layout, s.layout};
        s.visible_stages |= next.stages;
        s.visible_access |= next.access;
        return true;
    }
    // A write or a layout change: it waits for every earlier access. The host's reads are not
    // waited for here: the host reads after a fence, before it records the frame that writes again.
    const VkPipelineStageFlags2 earlier = s.write_stages | (s.read_stages & ~VK_PIPELINE_STAGE_2_HOST_BIT);
    d = {earlier, next.stages, s.write_access, next.access, discard ? VK_IMAGE_LAYOUT_UNDEFINED : s.layout, layout};
    if (writes) {
        s.write_stages = next.stages;
        s.write_access = next.access & write_access_bits;
        s.read_stages = s.visible_stages = VK_PIPELINE_STAGE_2_NONE;
        s.visible_access = VK_ACCESS_2_NONE;
    } else {
        // The layout change writes the image too, before `next.stages`: later reads wait for both.
        s.write_stages |= next.stages;
        s.read_stages = s.visible_stages = next.stages;
        s.visible_access = next.access;
    }
    s.layout = layout;
    // Nothing before it and no layout to change: the first write of a buffer needs no barrier.
    return earlier != VK_PIPELINE_STAGE_2_NONE || d.old_layout != d.new_layout;
}

}  // namespace

size_t hand_over(VkCommandBuffer cmd, const std::vector<ImageUse>& images, const std::vector<BufferUse>& buffers) {
    std::vector<VkImageMemoryBarrier2> image_barriers;
    std::vector<VkBufferMemoryBarrier2> buffer_barriers;
    Dependency d{};
    for (const ImageUse& u : images) {
        if (!next_use(u.image->state, u.access, u.access.layout, u.discard, d)) continue;
        VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
        b.srcStageMask = d.src_stages;
        b.srcAccessMask = d.src_access;
        b.dstStageMask = d.dst_stages;
        b.dstAccessMask = d.dst_access;
        b.oldLayout = d.old_layout;
        b.newLayout = d.new_layout;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = u.image->image;
        b.subresourceRange = {aspect_of(u.image->format), 0, 1, 0, 1};
        image_barriers.push_back(b);
    }
    for (const BufferUse& u : buffers) {
        if (!next_use(u.buffer->state, u.access, VK_IMAGE_LAYOUT_UNDEFINED, false, d)) continue;
        VkBufferMemoryBarrier2 b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2};
        b.srcStageMask = d.src_stages;
        b.srcAccessMask = d.src_access;
        b.dstStageMask = d.dst_stages;
        b.dstAccessMask = d.dst_access;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.buffer = u.buffer->buffer;
        b.size = VK_WHOLE_SIZE;
        buffer_barriers.push_back(b);
    }
    if (image_barriers.empty() && buffer_barriers.empty()) return 0;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = uint32_t(image_barriers.size());
    dep.pImageMemoryBarriers = image_barriers.data();
    dep.bufferMemoryBarrierCount = uint32_t(buffer_barriers.size());
    dep.pBufferMemoryBarriers = buffer_barriers.data();
    record_barrier(cmd, dep);
    return image_barriers.size() + buffer_barriers.size();
}

}  // namespace gpu
