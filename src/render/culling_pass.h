// Culling pass (compute): per 16x16 tile, the lights whose range touches the world-space box of
// the surface points the tile covers. The lighting pass then shades each pixel with its tile's list.
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/gbuffer_pass.h"
#include "render/lighting_pass.h"

namespace render {

// Per-tile light lists (TILE_LIGHT_CAPACITY indices per tile) and their lengths; a length above
// the capacity marks a tile that the lighting pass shades with every light.
struct TileLists {
    VkExtent2D tiles{};
    gpu::Buffer counts, indices;
};

VkExtent2D tile_grid(VkExtent2D image);
// `listed` = false gives one-element buffers: the all-lights method binds but never reads them.
TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, bool listed);

class CullingPass {
public:
    explicit CullingPass(const gpu::Context& ctx);
    // Expects the G-buffer in GENERAL, written; leaves the lists written for the compute stage.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const LightBuffer& lights, const gpu::Buffer& frame_params,
                const TileLists& lists);

private:
    const gpu::Context& ctx_;
    gpu::Pipeline pipelines_[2];  // by GBufferPrecision
};

}  // namespace render
