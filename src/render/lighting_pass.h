// Lighting pass (compute): reads the G-buffer and evaluates shaders/phong.glsl per pixel, over
// every light (deferred-naive), over its tile's list from the culling pass (deferred) or the light
// cut pass (deferred-tree), or over a cut of the light tree of its own (deferred-tree, where the
// tile's did not fit or its bound does not hold at the pixel).
#pragma once

#include <map>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/gbuffer_pass.h"
#include "render/light_buffer.h"
#include "render/specialisation.h"
#include "scene/scene.h"
#include "shared.h"

namespace render {

struct TileLists;
struct LightTree;

inline constexpr VkFormat lighting_output_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat error_bound_format = VK_FORMAT_R32_SFLOAT;

gpu::Image create_lighting_output(const gpu::Context& ctx, VkExtent2D extent);
// The lighting pass's list of the tiles that go on past the first light range: `tiles`, a
// TileContinuation and a tile index for each tile; `spare`, what the shader's writable binding
// of it points to in the later ranges, which read `tiles` (lighting.comp).
struct ContinuationBuffers {
    gpu::Buffer tiles, spare;
};
ContinuationBuffers create_tile_continuation(const gpu::Context& ctx, VkExtent2D extent);
// deferred-tree's per-pixel relative error bound, at `extent`; the other methods bind one of 1x1.
gpu::Image create_error_bound_image(const gpu::Context& ctx, VkExtent2D extent);

class LightingPass {
public:
    explicit LightingPass(const gpu::Context& ctx) : ctx_(ctx) {}
    // What the pass needs handed over: the G-buffer and the lists to read, `output` and
    // `error_bound` to overwrite, `stats` to zero and count into, `continued` to reset and fill
    // (create_tile_continuation) where the lights take more than one range.
    static gpu::PassUses uses(const GBuffer& gbuffer, const TileLists& lists, const gpu::Buffer& stats,
                              const ContinuationBuffers& continued, const gpu::Image& output,
                              const gpu::Image& error_bound);
    // Expects uses(...) handed over; leaves `output` and `stats` (TileStats per tile) written, and
    // with a tree `error_bound`. `tree`: deferred-tree's, whose pixels prove their tile's cut's
    // bound and may walk it; else null.
    void record(VkCommandBuffer cmd, const Specialisation& spec, const GBuffer& gbuffer, const LightBuffer& lights,
                const gpu::Buffer& frame_params, const TileLists& lists, const LightTree* tree, const gpu::Buffer& stats,
                const ContinuationBuffers& continued, const gpu::Image& output, const gpu::Image& error_bound);

private:
    const gpu::Pipeline& pipeline(const Specialisation& spec, GBufferPrecision precision);
    const gpu::Context& ctx_;
    // One per feature set and G-buffer precision, built on first use.
    std::map<std::pair<Specialisation, GBufferPrecision>, gpu::Pipeline> pipelines_;
};

}  // namespace render
