// Culling pass (compute, three dispatches): the boxes of each 8x8 tile's surface points per depth
// slice (shaders/tile_bounds.comp); every light against each coarse tile of 4x4 tiles
// (cull_coarse.comp); each tile against its coarse tile's list, the lights that reach it copied
// into a pool (cull_fine.comp). The lighting pass then shades each pixel with its tile's list.
#pragma once

#include <map>
#include <optional>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/gbuffer_pass.h"
#include "render/light_buffer.h"

namespace render {

// What the culling pass writes and the lighting pass reads.
struct TileLists {
    VkExtent2D tiles{}, coarse_tiles{};
    gpu::Buffer bounds;                 // TileBounds per tile
    gpu::Buffer coarse_counts;          // per coarse tile; > TILE_LIGHT_CAPACITY: overflowed
    gpu::Buffer coarse_indices;         // TILE_LIGHT_CAPACITY light indices per coarse tile
    gpu::BufferView coarse_index_view;  // R32_UINT
    gpu::Buffer lists;                  // TileList per tile
    gpu::Buffer pool;                   // every tile's lights, two RGBA32F texels each
    gpu::BufferView pool_view;          // RGBA32F
    gpu::Buffer pool_used;              // one uint: entries the tiles took this frame
    gpu::Buffer surfaces;               // TileSurface per tile (the light tree's cut)
    uint32_t pool_entries = 0;
};

// Who fills the lists: nobody (the all-lights method binds them but never reads them), the
// culling pass, or the light tree's cut pass.
enum class TileListUse { unused, culled, cut };

VkExtent2D tile_grid(VkExtent2D image);
// Buffers a use does not fill have one element. `pool_entries` sizes the pool (0: POOL_LIGHTS_PER_TILE per tile, or fewer when there are fewer
// lights); the device's buffer limits bound it either way.
TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, TileListUse use, uint32_t light_count,
                            uint32_t pool_entries = 0);

class CullingPass {
public:
    explicit CullingPass(const gpu::Context& ctx) : ctx_(ctx) {}
    // What the pass needs handed over: the G-buffer's positions to read, every list buffer to
    // write (the pool's counter zeroed first).
    static gpu::PassUses uses(const GBuffer& gbuffer, const TileLists& lists);
    // Expects uses(gbuffer, lists) handed over; leaves the lists and the pool written.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const LightBuffer& lights, const gpu::Buffer& frame_params,
                const TileLists& lists);

private:
    const gpu::Pipeline& bounds_pipeline(GBufferPrecision precision);
    const gpu::Context& ctx_;
    std::map<GBufferPrecision, gpu::Pipeline> bounds_pipelines_;  // built on first use
    std::optional<gpu::Pipeline> coarse_pipeline_, fine_pipeline_;
};

}  // namespace render
