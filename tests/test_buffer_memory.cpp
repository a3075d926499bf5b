// Where buffers live (gpu::BufferMemory): the memory type each kind gets on the devices shadelab
// meets, and the staged upload of what the host writes once.
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/barriers.h"
#include "gpu/commands.h"
#include "gpu/resources.h"
#include "gpu_test_support.h"

namespace {

using gpu::BufferMemory;
using test_support::gpu;

constexpr VkMemoryPropertyFlags device_local = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT,
                                host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                cached = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;

VkPhysicalDeviceMemoryProperties memory_types(std::initializer_list<VkMemoryPropertyFlags> types) {
    VkPhysicalDeviceMemoryProperties p{};
    for (VkMemoryPropertyFlags flags : types) p.memoryTypes[p.memoryTypeCount++] = {flags, 0};
    p.memoryHeapCount = 1;
    return p;
}

constexpr uint32_t every_type = ~0u;

// Catches: a choice that fails on a device without the memory it prefers, or that puts the lists in
// host memory (read across PCIe), uploads in the small BAR, or readback in uncached memory.
TEST(BufferMemory, EachKindGetsItsMemoryWhereTheDeviceHasIt) {
    // lavapipe: one type, device-local and host-visible (all host memory): every kind takes it.
    const auto lavapipe = memory_types({device_local | host | cached});
    for (BufferMemory m : {BufferMemory::gpu_only, BufferMemory::uniform, BufferMemory::staging, BufferMemory::readback})
        EXPECT_EQ(gpu::choose_memory_type(lavapipe, every_type, m), 0u);

    // A discrete GPU: VRAM, system memory (uncached, cached), and the BAR (host-visible VRAM).
    const auto discrete = memory_types({device_local, host, host | cached, device_local | host});
    EXPECT_EQ(gpu::choose_memory_type(discrete, every_type, BufferMemory::gpu_only), 0u);  // VRAM
    EXPECT_EQ(gpu::choose_memory_type(discrete, every_type, BufferMemory::uniform), 3u);   // the BAR
    EXPECT_EQ(gpu::choose_memory_type(discrete, every_type, BufferMemory::staging), 1u);   // not the BAR
    EXPECT_EQ(gpu::choose_memory_type(discrete, every_type, BufferMemory::readback), 2u);  // cached
    // Where the buffer may not use VRAM proper, the BAR is still device-local.
    EXPECT_EQ(gpu::choose_memory_type(discrete, every_type & ~1u, BufferMemory::gpu_only), 3u);

    // A device whose only memory is host-visible and not device-local: the GPU's buffers still get it.
    const auto host_only = memory_types({host});
    EXPECT_EQ(gpu::choose_memory_type(host_only, every_type, BufferMemory::gpu_only), 0u);
    EXPECT_EQ(gpu::choose_memory_type(host_only, every_type, BufferMemory::uniform), 0u);

    // The host's kinds need a mappable type: none among the allowed ones, no type.
    EXPECT_FALSE(gpu::choose_memory_type(discrete, 1u, BufferMemory::readback).has_value());
}

class BufferUpload : public test_support::GpuTest {};

// The words of a gpu_only buffer, copied to the host.
std::vector<uint32_t> read_back(const gpu::Context& ctx, const gpu::Buffer& buffer) {
    const gpu::Buffer back = gpu::create_buffer(ctx, buffer.size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, BufferMemory::readback);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    const VkBufferCopy region{0, 0, buffer.size};
    vkCmdCopyBuffer(cmd, buffer.buffer, back.buffer, 1, &region);
    gpu::buffer_barrier(cmd, back.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    runner.submit_and_wait();
    const auto* got = static_cast<const uint32_t*>(back.mapped);
    return std::vector<uint32_t>(got, got + buffer.size / sizeof(uint32_t));
}

// Catches: an upload that copies the wrong bytes or too few, maps the device buffer, or leaves a
// hazard the validation layer sees. (It does not see a missing barrier between the upload's
// submission and a later one once the fence was waited for: tried, the test still passed. That
// barrier, upload_staged's, is Vulkan's rule for device writes read by later commands.)
TEST_F(BufferUpload, WhatTheHostWroteReachesTheDeviceBuffer) {
    const gpu::Context& ctx = *gpu().ctx;
    std::vector<uint32_t> words(1000);
    std::iota(words.begin(), words.end(), 7u);
    const std::vector<uint32_t> expected = words;
    const gpu::Buffer uploaded = gpu::upload_buffer(ctx, std::move(words), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    EXPECT_EQ(uploaded.mapped, nullptr);  // gpu_only: the host never maps it
    ASSERT_EQ(uploaded.size, expected.size() * sizeof(uint32_t));

    EXPECT_EQ(read_back(ctx, uploaded), expected);
}

// Catches: a filled buffer whose bytes beyond what `fill` wrote are not zero (the light tree's
// empty nodes rely on it), or whose staged path (a discrete GPU's; lavapipe's memory is host-visible,
// so in place is the default there) copies the wrong bytes.
TEST_F(BufferUpload, AFilledBufferHoldsWhatTheFillWroteAndZerosElsewhere) {
    const gpu::Context& ctx = *gpu().ctx;
    std::vector<uint32_t> expected(1000, 0u);
    std::iota(expected.begin(), expected.begin() + 500, 11u);
    for (const bool in_place : {true, false}) {
        const gpu::Buffer filled = gpu::create_filled_buffer(
            ctx, expected.size() * sizeof(uint32_t), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
            VK_ACCESS_2_TRANSFER_READ_BIT,
            [&](void* memory) { std::memcpy(memory, expected.data(), 500 * sizeof(uint32_t)); }, in_place);
        EXPECT_EQ(filled.mapped, nullptr);  // gpu_only: not left mapped
        EXPECT_EQ(read_back(ctx, filled), expected) << (in_place ? "in place" : "staged");
    }
}

}  // namespace
