// G-buffer pass: rasterises the scene's world-space triangles into what the lighting pass reads.
//
// Layout (52 bytes per pixel):
//   position  RGBA32F  xyz world position, w = coverage (1 surface, 0 background)        16 B
//   normal    RGBA32F  xyz unit normal, w = shininess m                                  16 B
//   albedo    RGBA16   rgb = rho (UNORM)                                                  8 B
//   specular  RGBA16   rgb = rho_s (UNORM)                                                8 B
//   depth     D32F                                                                        4 B
// Reflectances are 16-bit: with 8 bits the rounding of rho alone (up to 1/510) was the largest
// error of the whole deferred path against exact geometry on flat surfaces (measured 1e-3 of peak).
// Positions are 32-bit so that a scene far from the origin keeps its lighting (fp16 loses
// about 8 units of position at 1e4).
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/scene_geometry.h"

namespace gpu {
struct Context;
}

namespace render {

inline constexpr VkFormat gbuffer_position_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat gbuffer_normal_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat gbuffer_albedo_format = VK_FORMAT_R16G16B16A16_UNORM;
inline constexpr VkFormat gbuffer_specular_format = VK_FORMAT_R16G16B16A16_UNORM;
inline constexpr VkFormat gbuffer_depth_format = VK_FORMAT_D32_SFLOAT;
inline constexpr int gbuffer_bytes_per_pixel = 16 + 16 + 8 + 8 + 4;

struct GBuffer {
    gpu::Image position, normal, albedo, specular, depth;
    // The colour images in binding order, for barriers and readback.
    std::vector<const gpu::Image*> color_images() const { return {&position, &normal, &albedo, &specular}; }
};

GBuffer create_gbuffer(const gpu::Context& ctx, VkExtent2D extent);

class GBufferPass {
public:
    explicit GBufferPass(const gpu::Context& ctx);
    // Leaves the colour images in GENERAL layout, written, for the compute stage to read.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const SceneGeometry& geometry, const gpu::Buffer& frame_params);

private:
    const gpu::Context& ctx_;
    gpu::Pipeline pipeline_;
};

}  // namespace render
