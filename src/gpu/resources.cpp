#include "gpu/resources.h"

#include <optional>
#include <string>

#include <glm/gtc/packing.hpp>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace gpu {
namespace {

// What a kind of memory must have, should have, and should rather not have (BufferMemory).
struct MemoryWish {
    VkMemoryPropertyFlags required, preferred, avoided;
};

constexpr VkMemoryPropertyFlags host_coherent = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
constexpr MemoryWish device_local{0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT};

MemoryWish wish(BufferMemory memory) {
    switch (memory) {
        case BufferMemory::gpu_only: return device_local;
        case BufferMemory::uniform: return {host_coherent, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0};
        case BufferMemory::staging: return {host_coherent, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT};
        case BufferMemory::readback: return {host_coherent, VK_MEMORY_PROPERTY_HOST_CACHED_BIT, 0};
    }
    return {host_coherent, 0, 0};
}

// Of the types `type_bits` allows that have every required property, the best: the preferred
// properties and none of the avoided, else the preferred ones, else none of the avoided, else any;
// among equals the first (of types with the same properties, Vulkan lists the faster first).
std::optional<uint32_t> find_memory_type(const VkPhysicalDeviceMemoryProperties& mem, uint32_t type_bits,
                                         const MemoryWish& w) {
    std::optional<uint32_t> best;
    int best_score = -1;
    for (uint32_t i = 0; i < mem.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags flags = mem.memoryTypes[i].propertyFlags;
        if (!(type_bits & (1u << i)) || (flags & w.required) != w.required) continue;
        const int score = ((flags & w.preferred) == w.preferred ? 2 : 0) + ((flags & w.avoided) == 0 ? 1 : 0);
        if (score > best_score) best = i, best_score = score;
    }
    return best;
}

Handle<VkDeviceMemory, vkFreeMemory> allocate(const Context& ctx, const VkMemoryRequirements& req,
                                              std::optional<uint32_t> type) {
    if (!type) throw VulkanError("device " + ctx.device_name() + " has no suitable memory type");
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = req.size;
    info.memoryTypeIndex = *type;
    Handle<VkDeviceMemory, vkFreeMemory> memory;
    VK_CHECK(vkAllocateMemory(ctx.device, &info, nullptr, memory.replace(ctx.device)));
    return memory;
}

}  // namespace

VkImageAspectFlags aspect_of(VkFormat format) {
    switch (format) {
        case VK_FORMAT_D16_UNORM:
        case VK_FORMAT_D32_SFLOAT:
        case VK_FORMAT_X8_D24_UNORM_PACK32: return VK_IMAGE_ASPECT_DEPTH_BIT;
        default: return VK_IMAGE_ASPECT_COLOR_BIT;
    }
}

std::optional<uint32_t> choose_memory_type(const VkPhysicalDeviceMemoryProperties& properties, uint32_t type_bits,
                                           BufferMemory memory) {
    return find_memory_type(properties, type_bits, wish(memory));
}

Buffer create_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, BufferMemory memory) {
    Buffer b;
    b.size = size;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VK_CHECK(vkCreateBuffer(ctx.device, &info, nullptr, b.buffer.replace(ctx.device)));
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    b.memory = allocate(ctx, req, choose_memory_type(ctx.memory_properties, req.memoryTypeBits, memory));
    VK_CHECK(vkBindBufferMemory(ctx.device, b.buffer, b.memory, 0));
    if (memory != BufferMemory::gpu_only) VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));
    return b;
}

namespace {

// `staging` copied into `b` (of its size, TRANSFER_DST), waited for and made visible to the readers.
void copy_staged(const Context& ctx, const Buffer& staging, const Buffer& b, VkPipelineStageFlags2 reader_stages,
                 VkAccessFlags2 reader_access) {
    CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    const VkBufferCopy region{0, 0, staging.size};
    vkCmdCopyBuffer(cmd, staging.buffer, b.buffer, 1, &region);
    // The barrier's second scope reaches every command submitted later on the queue: the readers.
    buffer_barrier(cmd, b.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, reader_stages,
                   reader_access);
    runner.submit_and_wait();
}

}  // namespace

Buffer upload_staged(const Context& ctx, const Buffer& staging, VkBufferUsageFlags usage,
                     VkPipelineStageFlags2 reader_stages, VkAccessFlags2 reader_access) {
    Buffer b = create_buffer(ctx, staging.size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferMemory::gpu_only);
    copy_staged(ctx, staging, b, reader_stages, reader_access);
    return b;  // written and waited for: nothing pending (its state stays the initial one)
}

Buffer create_filled_buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage,
                            VkPipelineStageFlags2 reader_stages, VkAccessFlags2 reader_access,
                            const std::function<void(void*)>& fill, bool in_place) {
    Buffer b = create_buffer(ctx, size, usage | VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferMemory::gpu_only);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(ctx.device, b.buffer, &req);
    const std::optional<uint32_t> type =
        choose_memory_type(ctx.memory_properties, req.memoryTypeBits, BufferMemory::gpu_only);
    const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if (in_place && type && (ctx.memory_properties.memoryTypes[*type].propertyFlags & host) == host) {
        // Host writes before a submission are visible to it (the submission's implicit host
        // dependency): no barrier, and the readers' scopes need nothing more.
        void* mapped = nullptr;
        VK_CHECK(vkMapMemory(ctx.device, b.memory, 0, VK_WHOLE_SIZE, 0, &mapped));
        std::memset(mapped, 0, size_t(size));
        fill(mapped);
        vkUnmapMemory(ctx.device, b.memory);
        return b;
    }
    const Buffer staging = create_buffer(ctx, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, BufferMemory::staging);
    std::memset(staging.mapped, 0, size_t(size));
    fill(staging.mapped);
    copy_staged(ctx, staging, b, reader_stages, reader_access);
    return b;
}

BufferView create_texel_view(const Context& ctx, const Buffer& buffer, VkFormat format) {
    BufferView v;
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer.buffer;
    info.format = format;
    info.range = VK_WHOLE_SIZE;
    VK_CHECK(vkCreateBufferView(ctx.device, &info, nullptr, v.view.replace(ctx.device)));
    return v;
}

Sampler create_linear_sampler(const Context& ctx) {
    Sampler s;
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = info.minFilter = VK_FILTER_LINEAR;
    info.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    info.maxLod = 0.0f;
    VK_CHECK(vkCreateSampler(ctx.device, &info, nullptr, s.sampler.replace(ctx.device)));
    return s;
}

Image create_texture(const Context& ctx, int width, int height, const float* rgba) {
    // RGBA16F: linear filtering of it is guaranteed by Vulkan (of RGBA32F it is not), and 11
    // significant bits are finer than any 8-bit source texture.
    Image image = create_image(ctx, {uint32_t(width), uint32_t(height)}, VK_FORMAT_R16G16B16A16_SFLOAT,
                               VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
    const size_t texels = size_t(width) * height;
    Buffer staging = create_buffer(ctx, texels * 8, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, BufferMemory::staging);
    auto* halves = static_cast<uint64_t*>(staging.mapped);  // four halves per texel
    for (size_t i = 0; i < texels; ++i)
        halves[i] = glm::packHalf4x16(glm::vec4(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]));
    CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    transition_images(cmd, {{image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                             VK_ACCESS_2_NONE, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL}});
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {uint32_t(width), uint32_t(height), 1};
    vkCmdCopyBufferToImage(cmd, staging.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
    // Read by the vertex (flat, Gouraud) and fragment stages of later submissions.
    transition_images(cmd, {{image.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                             VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                             VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                             VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL}});
    runner.submit_and_wait();
    image.state.layout = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;  // written and waited for: nothing pending
    return image;
}

Image create_image(const Context& ctx, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage) {
    VkImageFormatProperties limits;
    VkResult supported = vkGetPhysicalDeviceImageFormatProperties(ctx.physical_device, format, VK_IMAGE_TYPE_2D,
                                                                  VK_IMAGE_TILING_OPTIMAL, usage, 0, &limits);
    if (supported == VK_ERROR_FORMAT_NOT_SUPPORTED)
        throw VulkanError("device " + ctx.device_name() + " does not support image format " + std::to_string(format) +
                          " with usage " + std::to_string(usage));
    VK_CHECK(supported);
    if (extent.width > limits.maxExtent.width || extent.height > limits.maxExtent.height)
        throw VulkanError("image size " + std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                          " exceeds the device limit " + std::to_string(limits.maxExtent.width) + "x" +
                          std::to_string(limits.maxExtent.height));

    Image img;
    img.format = format;
    img.extent = extent;
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = format;
    info.extent = {extent.width, extent.height, 1};
    info.mipLevels = 1;
    info.arrayLayers = 1;
    info.samples = VK_SAMPLE_COUNT_1_BIT;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = usage;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VK_CHECK(vkCreateImage(ctx.device, &info, nullptr, img.image.replace(ctx.device)));
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(ctx.device, img.image, &req);
    img.memory =
        allocate(ctx, req, find_memory_type(ctx.memory_properties, req.memoryTypeBits, device_local));  // as gpu_only
    VK_CHECK(vkBindImageMemory(ctx.device, img.image, img.memory, 0));

    VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view.image = img.image;
    view.viewType = VK_IMAGE_VIEW_TYPE_2D;
    view.format = format;
    view.subresourceRange = {aspect_of(format), 0, 1, 0, 1};
    VK_CHECK(vkCreateImageView(ctx.device, &view, nullptr, img.view.replace(ctx.device)));
    return img;
}

}  // namespace gpu
