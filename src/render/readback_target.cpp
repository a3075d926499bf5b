#include "render/readback_target.h"

#include <cstring>
#include <stdexcept>

#include <glm/gtc/packing.hpp>

#include "gpu/barriers.h"
#include "render/view.h"

namespace render {
namespace {

size_t texel_bytes(VkFormat format) {
    switch (format) {
        case VK_FORMAT_R32G32B32A32_SFLOAT: return 16;
        case VK_FORMAT_R16G16B16A16_SFLOAT:
        case VK_FORMAT_R16G16B16A16_UNORM: return 8;
        case VK_FORMAT_R32_SFLOAT: return 4;
        default: throw std::invalid_argument("readback: unexpected image format");
    }
}

std::vector<glm::vec4> decode(const gpu::Image& image, const gpu::Buffer& b) {
    const size_t pixels = size_t(image.extent.width) * image.extent.height;
    std::vector<glm::vec4> out(pixels);
    switch (image.format) {
        case VK_FORMAT_R32G32B32A32_SFLOAT: std::memcpy(out.data(), b.mapped, pixels * sizeof(glm::vec4)); break;
        case VK_FORMAT_R16G16B16A16_SFLOAT: {
            const auto* texels = static_cast<const uint32_t*>(b.mapped);  // two halves per word
            for (size_t i = 0; i < pixels; ++i)
                out[i] = glm::vec4(glm::unpackHalf2x16(texels[2 * i]), glm::unpackHalf2x16(texels[2 * i + 1]));
            break;
        }
        default: {  // R16G16B16A16_UNORM
            const auto* texels = static_cast<const uint16_t*>(b.mapped);
            for (size_t i = 0; i < pixels; ++i)
                out[i] = glm::vec4(texels[4 * i], texels[4 * i + 1], texels[4 * i + 2], texels[4 * i + 3]) / 65535.0f;
        }
    }
    return out;
}

// A readback buffer's contents as `T`s.
template <typename T>
std::vector<T> elements(const gpu::Buffer& b) {
    std::vector<T> out(b.size / sizeof(T));
    std::memcpy(out.data(), b.mapped, out.size() * sizeof(T));
    return out;
}

}  // namespace

ReadbackTarget::ReadbackTarget(const gpu::Context& ctx, const ViewTargets& targets) {
    std::vector<const gpu::Image*> images;
    if (targets.gbuffer) images = targets.gbuffer->color_images();
    if (targets.color()) images.push_back(targets.color());
    const MethodPasses m = method_passes(targets.method);
    if (targets.error_bound && m.light_cut) images.push_back(&*targets.error_bound);
    gbuffer_ = bool(targets.gbuffer);
    color_ = targets.color() != nullptr;
    error_bound_ = targets.error_bound && m.light_cut;
    for (const gpu::Image* image : images) {
        const VkDeviceSize bytes = VkDeviceSize(image->extent.width) * image->extent.height * texel_bytes(image->format);
        copies_.push_back(
            {image, gpu::create_buffer(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::BufferMemory::readback)});
    }
    if (!targets.lists || !(m.culling || m.light_cut)) return;
    std::vector<const gpu::Buffer*> sources{&targets.lists->lists, &targets.lists->pool_used};
    if (m.culling) sources.push_back(&targets.lists->coarse_counts);
    for (const gpu::Buffer* b : sources)
        list_copies_.push_back(
            {b, gpu::create_buffer(ctx, b->size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::BufferMemory::readback)});
}

void ReadbackTarget::record(VkCommandBuffer cmd, const FrameOutput& frame) {
    std::vector<gpu::ImageUse> sources;
    std::vector<gpu::BufferUse> buffers, host;  // what the copies read and write; what the host reads
    for (const Copy& c : copies_) {
        sources.push_back({c.image, gpu::use::copy_read});
        buffers.push_back({&c.buffer, gpu::use::copy_write});
        host.push_back({&c.buffer, gpu::use::host_read});
    }
    for (const BufferCopy& c : list_copies_) {
        buffers.push_back({c.source, gpu::use::copy_read});
        buffers.push_back({&c.buffer, gpu::use::copy_write});
        host.push_back({&c.buffer, gpu::use::host_read});
    }
    gpu::hand_over(cmd, sources, buffers);
    for (const Copy& c : copies_) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {c.image->extent.width, c.image->extent.height, 1};
        vkCmdCopyImageToBuffer(cmd, c.image->image, VK_IMAGE_LAYOUT_GENERAL, c.buffer.buffer, 1, &region);
    }
    for (const BufferCopy& c : list_copies_) {
        const VkBufferCopy region{0, 0, c.buffer.size};
        vkCmdCopyBuffer(cmd, c.source->buffer, c.buffer.buffer, 1, &region);
    }
    // The statistics are read where the lighting pass wrote them (a readback buffer).
    host.push_back({&frame.inputs.stats, gpu::use::host_read});
    gpu::hand_over(cmd, {}, host);
}

std::vector<glm::vec4> ReadbackTarget::position() const {
    return gbuffer_ ? decode(*copies_[0].image, copies_[0].buffer) : std::vector<glm::vec4>{};
}
std::vector<glm::vec4> ReadbackTarget::normal() const {
    return gbuffer_ ? decode(*copies_[1].image, copies_[1].buffer) : std::vector<glm::vec4>{};
}
std::vector<glm::vec4> ReadbackTarget::albedo() const {
    return gbuffer_ ? decode(*copies_[2].image, copies_[2].buffer) : std::vector<glm::vec4>{};
}
std::vector<glm::vec4> ReadbackTarget::specular() const {
    return gbuffer_ ? decode(*copies_[3].image, copies_[3].buffer) : std::vector<glm::vec4>{};
}

std::vector<float> ReadbackTarget::color() const {
    return color_ ? elements<float>(copies_[copies_.size() - (error_bound_ ? 2 : 1)].buffer) : std::vector<float>{};
}

std::vector<float> ReadbackTarget::error_bound() const {
    return error_bound_ ? elements<float>(copies_.back().buffer) : std::vector<float>{};
}

std::vector<shared::TileList> ReadbackTarget::tile_lists() const {
    return list_copies_.empty() ? std::vector<shared::TileList>{} : elements<shared::TileList>(list_copies_[0].buffer);
}

uint32_t ReadbackTarget::pool_used() const {
    return list_copies_.empty() ? 0 : *static_cast<const uint32_t*>(list_copies_[1].buffer.mapped);
}

std::vector<uint32_t> ReadbackTarget::coarse_counts() const {
    return list_copies_.size() < 3 ? std::vector<uint32_t>{} : elements<uint32_t>(list_copies_[2].buffer);
}

}  // namespace render
