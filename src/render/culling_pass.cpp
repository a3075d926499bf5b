#include "render/culling_pass.h"

#include <algorithm>
#include <string>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "gpu/vk_check.h"
#include "render/compute_step.h"
#include "shared.h"

namespace render {

namespace {
constexpr VkShaderStageFlags compute = VK_SHADER_STAGE_COMPUTE_BIT;

// Each step's bindings, in binding order (shaders/tile_bounds.comp, cull_coarse.comp, cull_fine.comp).
using namespace gpu::binding;
constexpr gpu::Binding bounds_bindings[] = {{uniform, "FrameBlock"}, {image, "g_position"}, {storage, "Bounds"}};
constexpr gpu::Binding coarse_bindings[] = {
    {uniform, "FrameBlock"}, {storage, "Bounds"}, {texels, "lights"}, {storage, "CoarseCounts"}, {storage, "CoarseLights"}};
constexpr gpu::Binding fine_bindings[] = {{uniform, "FrameBlock"},   {storage, "Bounds"},      {texels, "lights"},
                                          {storage, "CoarseCounts"}, {texels, "coarse_light"}, {storage, "Lists"},
                                          {storage, "ListPool"},     {storage, "PoolUse"}};
}  // namespace

VkExtent2D tile_grid(VkExtent2D image) { return {groups(image.width, TILE_SIZE), groups(image.height, TILE_SIZE)}; }

TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, TileListUse use, uint32_t light_count,
                            uint32_t pool_entries) {
    const bool listed = use != TileListUse::unused, culled = use == TileListUse::culled;
    TileLists l;
    l.tiles = tile_grid(image);
    l.coarse_tiles = {groups(l.tiles.width, COARSE_TILE_TILES), groups(l.tiles.height, COARSE_TILE_TILES)};
    const VkDeviceSize tiles = listed ? VkDeviceSize(l.tiles.width) * l.tiles.height : 1;
    const VkDeviceSize coarse = culled ? VkDeviceSize(l.coarse_tiles.width) * l.coarse_tiles.height : 1;
    const VkPhysicalDeviceLimits& limits = ctx.properties.limits;
    const VkDeviceSize coarse_bytes = coarse * TILE_LIGHT_CAPACITY * sizeof(uint32_t);
    if (coarse_bytes > limits.maxStorageBufferRange || coarse * TILE_LIGHT_CAPACITY > limits.maxTexelBufferElements)
        throw gpu::VulkanError("image " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                               " is too large for the coarse light lists on " + ctx.device_name() +
                               "; use a smaller --size");
    // The pool: POOL_LIGHTS_PER_TILE per tile on average (CUT_POOL_PER_TILE for the light tree's
    // cuts; no more than every tile listing every light), or `pool_entries`; at most what one storage buffer and one texel buffer may hold. A
    // tile that finds it full is shaded with its coarse tile's list instead.
    const uint32_t per_tile = use == TileListUse::cut ? CUT_POOL_PER_TILE : POOL_LIGHTS_PER_TILE;
    VkDeviceSize entries =
        pool_entries > 0 ? pool_entries : tiles * std::min<uint32_t>(std::max(light_count, 1u), per_tile);
    entries = std::min<VkDeviceSize>({entries, limits.maxStorageBufferRange / sizeof(shared::GpuLight),
                                      limits.maxTexelBufferElements / 2, 0x7FFFFFFFu / 2});
    if (!listed) entries = 1;
    l.pool_entries = uint32_t(entries);

    // All device-local: the passes write and read them per tile and per pixel (the pool is the
    // largest buffer of a render, ~118 MB at 1280x720). The host sees only what the statistics
    // need (lists, coarse counts, pool use), copied out by the readback (ReadbackTarget): hence
    // their TRANSFER_SRC.
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, read_back = VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    const VkBufferUsageFlags texels = storage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    const auto device_buffer = [&](VkDeviceSize bytes, VkBufferUsageFlags usage) {
        return gpu::create_buffer(ctx, bytes, usage, gpu::BufferMemory::gpu_only);
    };
    l.bounds = device_buffer((culled ? tiles : 1) * sizeof(shared::TileBounds), storage);
    l.surfaces = device_buffer((use == TileListUse::cut ? tiles : 1) * sizeof(shared::TileSurface), storage);
    l.coarse_counts = device_buffer(coarse * sizeof(uint32_t), storage | read_back);
    l.coarse_indices = device_buffer(coarse_bytes, texels);
    l.coarse_index_view = gpu::create_texel_view(ctx, l.coarse_indices, VK_FORMAT_R32_UINT);
    l.lists = device_buffer(tiles * sizeof(shared::TileList), storage | read_back);
    l.pool = device_buffer(entries * sizeof(shared::GpuLight), texels);
    l.pool_view = gpu::create_texel_view(ctx, l.pool, VK_FORMAT_R32G32B32A32_SFLOAT);
    l.pool_used = device_buffer(sizeof(uint32_t), storage | VK_BUFFER_USAGE_TRANSFER_DST_BIT | read_back);
    return l;
}

gpu::PassUses CullingPass::uses(const GBuffer& g, const TileLists& l) {
    return {{{&g.position, gpu::use::compute_read}},
            {{&l.bounds, gpu::use::compute_read_write},
             {&l.coarse_counts, gpu::use::compute_read_write},
             {&l.coarse_indices, gpu::use::compute_read_write},
             {&l.lists, gpu::use::compute_read_write},
             {&l.pool, gpu::use::compute_read_write},
             {&l.pool_used, gpu::use::cleared_then_compute}}};
}

const gpu::Pipeline& CullingPass::bounds_pipeline(GBufferPrecision precision) {
    auto it = bounds_pipelines_.find(precision);
    if (it != bounds_pipelines_.end()) return it->second;
    const auto spirv =
        precision == GBufferPrecision::fp32 ? gpu::shaders::tile_bounds_comp() : gpu::shaders::tile_bounds_fp16_comp();
    return bounds_pipelines_.emplace(precision, create_compute_step(ctx_, "tile_bounds", spirv, bounds_bindings))
        .first->second;
}

void CullingPass::record(VkCommandBuffer cmd, const GBuffer& g, const LightBuffer& lights, const gpu::Buffer& frame_params,
                         const TileLists& l) {
    if (!coarse_pipeline_)
        coarse_pipeline_ = create_compute_step(ctx_, "cull_coarse", gpu::shaders::cull_coarse_comp(), coarse_bindings,
                                               sizeof(shared::LightRange));
    if (!fine_pipeline_)
        fine_pipeline_ = create_compute_step(ctx_, "cull_fine", gpu::shaders::cull_fine_comp(), fine_bindings,
                                             sizeof(shared::FineCullStep));

    zero_for_compute(cmd, l.pool_used);  // the pool is handed out from zero each frame

    bind_compute_step(ctx_, cmd, bounds_pipeline(g.precision), {frame_params.buffer, g.position.view, l.bounds.buffer});
    vkCmdDispatch(cmd, groups(l.tiles.width, CULL_GROUP), groups(l.tiles.height, CULL_GROUP), 1);
    written_for_compute(cmd, {&l.bounds});

    // The lights in bounded ranges (llvmpipe's loop limit), each appending to the lists in order.
    const std::vector<shared::LightRange> ranges = light_ranges(lights.count);
    bind_compute_step(
        ctx_, cmd, *coarse_pipeline_,
        {frame_params.buffer, l.bounds.buffer, lights.view.view, l.coarse_counts.buffer, l.coarse_indices.buffer});
    for (size_t r = 0; r < ranges.size(); ++r) {
        if (r > 0)
            written_for_compute(cmd, {&l.coarse_counts, &l.coarse_indices}, VK_PIPELINE_STAGE_2_NONE,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        vkCmdPushConstants(cmd, coarse_pipeline_->layout, compute, 0, sizeof(shared::LightRange), &ranges[r]);
        vkCmdDispatch(cmd, groups(l.coarse_tiles.width, CULL_GROUP), groups(l.coarse_tiles.height, CULL_GROUP), 1);
    }
    written_for_compute(cmd, {&l.coarse_counts, &l.coarse_indices});

    // One dispatch counts and copies; where the candidates take more than one range, every range
    // counts, then every range copies.
    std::vector<shared::FineCullStep> steps;
    for (const shared::LightRange& range : ranges) steps.push_back({range, {CULL_COUNT | CULL_COPY, 0, 0, 0}});
    if (steps.size() > 1) {
        for (shared::FineCullStep& step : steps) step.phase.x = CULL_COUNT;
        for (const shared::LightRange& range : ranges) steps.push_back({range, {CULL_COPY, 0, 0, 0}});
    }
    bind_compute_step(ctx_, cmd, *fine_pipeline_,
                      {frame_params.buffer, l.bounds.buffer, lights.view.view, l.coarse_counts.buffer,
                       l.coarse_index_view.view, l.lists.buffer, l.pool.buffer, l.pool_used.buffer});
    for (size_t k = 0; k < steps.size(); ++k) {
        if (k > 0)
            written_for_compute(cmd, {&l.lists, &l.pool, &l.pool_used}, VK_PIPELINE_STAGE_2_NONE,
                                VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        vkCmdPushConstants(cmd, fine_pipeline_->layout, compute, 0, sizeof(shared::FineCullStep), &steps[k]);
        vkCmdDispatch(cmd, l.coarse_tiles.width, l.coarse_tiles.height, 1);
    }
}

}  // namespace render
