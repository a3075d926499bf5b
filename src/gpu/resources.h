// Thin RAII owners of Vulkan buffers and images, each with its own memory allocation.
// shadelab allocates a handful of resources per render, so a sub-allocator would buy nothing.
#pragma once

#include <cstddef>
#include <cstring>
#include <functional>
#include <optional>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/handle.h"

namespace gpu {

struct Context;

// Where the commands recorded so far left a resource, kept by gpu::hand_over (gpu/barriers.h):
// recording state, so it travels with the resource and is mutable on a const one.
struct ResourceState {
    VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkPipelineStageFlags2 write_stages = VK_PIPELINE_STAGE_2_NONE;  // the last write, and any layout change since
    VkAccessFlags2 write_access = VK_ACCESS_2_NONE;
    VkPipelineStageFlags2 read_stages = VK_PIPELINE_STAGE_2_NONE;     // reads since then
    VkPipelineStageFlags2 visible_stages = VK_PIPELINE_STAGE_2_NONE;  // where a barrier made the write visible
    VkAccessFlags2 visible_access = VK_ACCESS_2_NONE;
};

// Members die in reverse order: the buffer before its memory (freeing it unmaps it).
struct Buffer {
    Handle<VkDeviceMemory, vkFreeMemory> memory;
    Handle<VkBuffer, vkDestroyBuffer> buffer;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // the host's kinds (all but gpu_only) stay mapped for their lifetime
    mutable ResourceState state;
};

// Where a buffer's memory lies, chosen by who touches it once it exists. On a discrete GPU,
// host-visible memory is system memory that shaders reach across PCIe (a fraction of VRAM's
// bandwidth, at the bus's latency), so what the passes read or write per pixel or per tile must be
// device-local. On lavapipe every kind is the same host memory (its memory types are all
// device-local and host-visible), so the choice costs nothing there.
enum class BufferMemory {
    // Only the GPU reads and writes it: the tile lists, the list pool, the passes' scratch, and the
    // scene's lights, light tree and geometry once upload_buffer has copied them in. Device-local,
    // not mapped; memory the host cannot see where the device has it (a GPU's host-visible VRAM,
    // the BAR, is small and better left to `uniform`); on a device whose only memory is
    // host-visible, that.
    gpu_only,
    // Small, written by the host before frames, read by shaders (the frame parameters): mapped and
    // coherent, device-local too where the device has such memory (the BAR), so the shaders'
    // reads stay on the device.
    uniform,
    // Written by the host, then copied by the GPU (uploads): mapped and coherent; not device-local
    // where there is a choice, so that a large upload does not take the BAR.
    staging,
    // Written by the GPU, read by the host after a fence (image and list copies, the per-tile
    // statistics): mapped and coherent, host-cached where the device offers it, since uncached
    // reads of system memory are slow.
    readback,
};

Buffer create_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferMemory memory);

// The aspect of an image of `format`: depth for the depth formats, colour otherwise.
VkImageAspectFlags aspect_of(VkFormat format);

// The memory type create_buffer gives a buffer of kind `memory` among the types `type_bits`
// allows (a VkMemoryRequirements' memoryTypeBits); none where no allowed type is host-visible and
// coherent for a kind the host maps.
std::optional<uint32_t> choose_memory_type(const VkPhysicalDeviceMemoryProperties& properties, uint32_t type_bits,
                                           BufferMemory memory);

// A gpu_only buffer of `staging`'s size holding what the host wrote into it (`staging` being a
// BufferMemory::staging buffer with TRANSFER_SRC usage): copied on the GPU, waited for, and made
// visible to `reader_stages` / `reader_access`, which later submissions read it with. `usage` gets
// TRANSFER_DST added.
Buffer upload_staged(const Context& ctx, const Buffer& staging, VkBufferUsageFlags usage,
                     VkPipelineStageFlags2 reader_stages, VkAccessFlags2 reader_access);

// A gpu_only buffer of `size` bytes that `fill` writes, once, from the host (`fill` gets a pointer
// to `size` bytes, zeroed): in the buffer's own memory where that is host-visible and coherent
// (lavapipe, and integrated GPUs: one copy, no transfer), else in a staging buffer then copied,
// as upload_staged does. Made visible to `reader_stages` / `reader_access`. `usage` gets TRANSFER_DST
// added. `in_place` false: always staged, as on a discrete GPU (for tests on lavapipe).
Buffer create_filled_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                            VkPipelineStageFlags2 reader_stages, VkAccessFlags2 reader_access,
                            const std::function<void(void*)>& fill, bool in_place = true);

// For data the host writes once: `contents` staged and uploaded (upload_staged). It is freed
// before the device buffer is allocated, so on lavapipe, where both are host memory, the peak
// stays one host copy and one buffer, what scene::estimate_memory counts. Not empty: Vulkan has
// no empty buffers.
template <typename T>
Buffer upload_buffer(const Context& ctx, std::vector<T> contents, VkBufferUsageFlags usage,
                     VkPipelineStageFlags2 reader_stages, VkAccessFlags2 reader_access) {
    const VkDeviceSize bytes = contents.size() * sizeof(T);
    const Buffer staging = create_buffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, BufferMemory::staging);
    std::memcpy(staging.mapped, contents.data(), bytes);
    std::vector<T>().swap(contents);
    return upload_staged(ctx, staging, usage, reader_stages, reader_access);
}

// A typed view of a buffer, for a uniform texel buffer.
struct BufferView {
    Handle<VkBufferView, vkDestroyBufferView> view;
};

BufferView create_texel_view(const Context& ctx, const Buffer& buffer, VkFormat format);

// Members die in reverse order: the view, then the image, then its memory.
struct Image {
    Handle<VkDeviceMemory, vkFreeMemory> memory;
    Handle<VkImage, vkDestroyImage> image;
    Handle<VkImageView, vkDestroyImageView> view;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    mutable ResourceState state;
};

// A 2D device-local image with one mip level and a view of all of it. Throws if the device
// does not support `format` for `usage`.
Image create_image(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage);

// A sampler: linear filtering, repeat addressing (glTF's default wrap), no mipmaps.
struct Sampler {
    Handle<VkSampler, vkDestroySampler> sampler;
};

Sampler create_linear_sampler(const Context& ctx);

// A sampled RGBA16F image holding `rgba` (width*height*4 linear floats, top row first), in
// SHADER_READ_ONLY_OPTIMAL layout. Uploads through a staging buffer and waits for the copy.
Image create_texture(const Context& ctx, int width, int height, const float* rgba);

}  // namespace gpu
