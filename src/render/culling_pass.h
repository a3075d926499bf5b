// Culling pass (compute): per 16x16 tile, the lights whose range touches the box of the tile's
// surface points in any of its depth slices (shaders/cull.comp). The lighting pass then shades each
// pixel with its tile's list.
#pragma once

#include <map>

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/gbuffer_pass.h"
#include "render/light_buffer.h"
#include "render/specialisation.h"

namespace render {

// Per-tile light lists (`capacity` indices per tile) and their lengths; a length above the
// capacity marks a tile that the lighting pass shades with every light.
struct TileLists {
    VkExtent2D tiles{};
    uint32_t capacity = 0;  // TILE_LIGHT_CAPACITY, or fewer for images too large for it
    gpu::Buffer counts, indices;
};

VkExtent2D tile_grid(VkExtent2D image);
// `listed` = false gives one-element buffers: the all-lights method binds but never reads them.
TileLists create_tile_lists(const gpu::Context& ctx, VkExtent2D image, bool listed);

class CullingPass {
public:
    explicit CullingPass(const gpu::Context& ctx) : ctx_(ctx) {}
    // Expects the G-buffer in GENERAL, written; leaves the lists written for the compute stage.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const LightBuffer& lights, const gpu::Buffer& frame_params,
                const TileLists& lists);

private:
    const gpu::Pipeline& pipeline(GBufferPrecision precision, uint32_t capacity);
    const gpu::Context& ctx_;
    std::map<std::pair<GBufferPrecision, uint32_t>, gpu::Pipeline> pipelines_;  // built on first use
};

}  // namespace render
