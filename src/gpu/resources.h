// Thin RAII owners of Vulkan buffers and images, each with its own memory allocation.
// shadelab allocates a handful of resources per render, so a sub-allocator would buy nothing.
#pragma once

#include <cstddef>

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
    VkPipelineStageFlags2 read_stages = VK_PIPELINE_STAGE_2_NONE;  // reads since then
    VkPipelineStageFlags2 visible_stages = VK_PIPELINE_STAGE_2_NONE;  // where a barrier made the write visible
    VkAccessFlags2 visible_access = VK_ACCESS_2_NONE;
};

// Members die in reverse order: the buffer before its memory (freeing it unmaps it).
struct Buffer {
    Handle<VkDeviceMemory, vkFreeMemory> memory;
    Handle<VkBuffer, vkDestroyBuffer> buffer;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // host-visible buffers stay mapped for their lifetime
    mutable ResourceState state;
};

// Host-visible and coherent: used for uploads, uniforms and readback, which on lavapipe (and for
// the small sizes here on a GPU) costs nothing measurable against the passes.
Buffer create_host_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage);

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
