// G-buffer pass: rasterises the scene's (camera-relative) triangles into what the lighting pass reads.
//
// Layout (52 bytes per pixel; 36 with GBufferPrecision::fp16):
//   position  RGBA32F  xyz position relative to the camera, w = coverage (1 surface, 0 none) 16 B
//   normal    RGBA32F  xyz unit normal, w = shininess m                                  16 B
//             (fp16: both RGBA16F, 8 B each; the benchmark measures what that costs)
//   albedo    RGBA16   rgb = rho (UNORM)                                                  8 B
//   specular  RGBA16   rgb = rho_s (UNORM)                                                8 B
//   depth     D32F                                                                        4 B
// Reflectances are 16-bit: with 8 bits the rounding of rho alone (up to 1/510) was the largest
// error of the whole deferred path against exact geometry on flat surfaces (measured 1e-3 of peak).
// Positions are relative to the camera (render/scene_geometry.h), so their float error grows with
// the distance from the camera, not from the world origin. fp16 has 11 significant bits: 10 units
// from the camera a position is off by up to 0.008 (lavapipe rounds fp16 stores toward zero: a
// full ulp); the benchmark's precision study measures what that costs.
//
// fp16 ends at 65504: beyond it a store saturates (or becomes Inf) without a word. So an fp16
// G-buffer is used only where every vertex lies within fp16_distance_limit of the camera (every
// surface point lies within its triangle's vertices, so within that distance too, and each
// coordinate is at most the distance); otherwise the renderer falls back to fp32 and says why
// (Frame::gbuffer_fallback). The limit is half of 65504: a margin for the rasteriser's
// interpolation, which keeps within the vertices only up to rounding, that needs no finer
// analysis (and that far out fp16 positions are 16 units apart). The shininess in normal.w is at
// most 10000 (scene files and glTF extras are checked on load), well inside fp16.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/barriers.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/scene_geometry.h"

namespace gpu {
struct Context;
}

namespace render {

enum class GBufferPrecision { fp32, fp16 };  // of positions and normals
VkFormat gbuffer_geometry_format(GBufferPrecision precision);
int gbuffer_bytes_per_pixel(GBufferPrecision precision);
inline constexpr double fp16_max = 65504.0;  // the largest finite half float
inline constexpr double fp16_distance_limit = fp16_max / 2.0;
// Why an fp16 G-buffer cannot hold `geometry` (one line, for the user), or "" when it can.
std::string fp16_gbuffer_problem(const SceneGeometry& geometry);
inline constexpr VkFormat gbuffer_albedo_format = VK_FORMAT_R16G16B16A16_UNORM;
inline constexpr VkFormat gbuffer_specular_format = VK_FORMAT_R16G16B16A16_UNORM;
inline constexpr VkFormat gbuffer_depth_format = VK_FORMAT_D32_SFLOAT;

struct GBuffer {
    GBufferPrecision precision = GBufferPrecision::fp32;
    gpu::Image position, normal, albedo, specular, depth;
    // The colour images in binding order, for barriers and readback.
    std::vector<const gpu::Image*> color_images() const { return {&position, &normal, &albedo, &specular}; }
};

GBuffer create_gbuffer(const gpu::Context& ctx, VkExtent2D extent, GBufferPrecision precision);

class GBufferPass {
public:
    explicit GBufferPass(const gpu::Context& ctx) : ctx_(ctx) {}
    // What the pass needs handed over (gpu::hand_over): every image as an attachment, all of it
    // overwritten (cleared).
    static gpu::PassUses uses(const GBuffer& gbuffer);
    // Expects uses(gbuffer) handed over; leaves the images written as attachments.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const SceneGeometry& geometry,
                const gpu::Buffer& frame_params);

private:
    const gpu::Pipeline& pipeline(GBufferPrecision precision, bool textured);
    const gpu::Context& ctx_;
    std::map<std::pair<GBufferPrecision, bool>, gpu::Pipeline> pipelines_;  // built on first use
};

}  // namespace render
