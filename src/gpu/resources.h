// Thin RAII owners of Vulkan buffers and images, each with its own memory allocation.
// shadelab allocates a handful of resources per render, so a sub-allocator would buy nothing.
#pragma once

#include <cstddef>
#include <utility>

#include <vulkan/vulkan.h>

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

struct Buffer {
    VkDevice device = VK_NULL_HANDLE;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;  // host-visible buffers stay mapped for their lifetime
    mutable ResourceState state;

    Buffer() = default;
    Buffer(Buffer&& other) noexcept { swap(other); }
    Buffer& operator=(Buffer&& other) noexcept { swap(other); return *this; }
    Buffer(const Buffer&) = delete;
    Buffer& operator=(const Buffer&) = delete;
    ~Buffer();
    void swap(Buffer& o) noexcept {
        std::swap(device, o.device); std::swap(buffer, o.buffer); std::swap(memory, o.memory);
        std::swap(size, o.size); std::swap(mapped, o.mapped); std::swap(state, o.state);
    }
};

// Host-visible and coherent: used for uploads, uniforms and readback, which on lavapipe (and for
// the small sizes here on a GPU) costs nothing measurable against the passes.
Buffer create_host_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage);

// A typed view of a buffer, for a uniform texel buffer.
struct BufferView {
    VkDevice device = VK_NULL_HANDLE;
    VkBufferView view = VK_NULL_HANDLE;

    BufferView() = default;
    BufferView(BufferView&& o) noexcept { std::swap(device, o.device); std::swap(view, o.view); }
    BufferView& operator=(BufferView&& o) noexcept { std::swap(device, o.device); std::swap(view, o.view); return *this; }
    BufferView(const BufferView&) = delete;
    BufferView& operator=(const BufferView&) = delete;
    ~BufferView();
};

BufferView create_texel_view(const Context& ctx, const Buffer& buffer, VkFormat format);

struct Image {
    VkDevice device = VK_NULL_HANDLE;
    VkImage image = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkImageView view = VK_NULL_HANDLE;
    VkFormat format = VK_FORMAT_UNDEFINED;
    VkExtent2D extent{};
    mutable ResourceState state;

    Image() = default;
    Image(Image&& other) noexcept { swap(other); }
    Image& operator=(Image&& other) noexcept { swap(other); return *this; }
    Image(const Image&) = delete;
    Image& operator=(const Image&) = delete;
    ~Image();
    void swap(Image& o) noexcept {
        std::swap(device, o.device); std::swap(image, o.image); std::swap(memory, o.memory);
        std::swap(view, o.view); std::swap(format, o.format); std::swap(extent, o.extent);
        std::swap(state, o.state);
    }
};

// A 2D device-local image with one mip level and a view of all of it. Throws if the device
// does not support `format` for `usage`.
Image create_image(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage);

// A sampler: linear filtering, repeat addressing (glTF's default wrap), no mipmaps.
struct Sampler {
    VkDevice device = VK_NULL_HANDLE;
    VkSampler sampler = VK_NULL_HANDLE;

    Sampler() = default;
    Sampler(Sampler&& o) noexcept { std::swap(device, o.device); std::swap(sampler, o.sampler); }
    Sampler& operator=(Sampler&& o) noexcept { std::swap(device, o.device); std::swap(sampler, o.sampler); return *this; }
    Sampler(const Sampler&) = delete;
    Sampler& operator=(const Sampler&) = delete;
    ~Sampler();
};

Sampler create_linear_sampler(const Context& ctx);

// A sampled RGBA16F image holding `rgba` (width*height*4 linear floats, top row first), in
// SHADER_READ_ONLY_OPTIMAL layout. Uploads through a staging buffer and waits for the copy.
Image create_texture(const Context& ctx, int width, int height, const float* rgba);

}  // namespace gpu
