// Light cut pass (compute, two dispatches; the deferred-tree method): what each 8x8 tile's surface
// is (shaders/tile_surface.comp), then per tile a cut of the light tree within the scene's error
// bound E, copied into the list pool (light_cut.comp). The lighting pass then shades each pixel
// with its tile's cut, as the tiled method shades with its list.
#pragma once

#include <map>
#include <optional>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/culling_pass.h"
#include "render/gbuffer_pass.h"
#include "render/light_buffer.h"
#include "render/light_tree.h"

namespace render {

class LightCutPass {
public:
    explicit LightCutPass(const gpu::Context& ctx) : ctx_(ctx) {}
    static gpu::PassUses uses(const GBuffer& gbuffer, const TileLists& lists);
    // Expects uses(gbuffer, lists) handed over, `lists` made with TileListUse::cut; leaves the
    // lists and the pool written.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const LightTree& tree, const LightBuffer& lights,
                const gpu::Buffer& frame_params, const TileLists& lists);

private:
    const gpu::Pipeline& surface_pipeline(GBufferPrecision precision);
    const gpu::Context& ctx_;
    std::map<GBufferPrecision, gpu::Pipeline> surface_pipelines_;  // built on first use
    std::optional<gpu::Pipeline> cut_pipeline_;
};

}  // namespace render
