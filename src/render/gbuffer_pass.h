// G-buffer pass: rasterises the scene's world-space triangles into what the lighting pass reads.
//
// Layout (44 bytes per pixel):
//   position  RGBA32F  xyz world position, w = coverage (1 surface, 0 background)        16 B
//   normal    RGBA32F  xyz unit normal, w = shininess m                                  16 B
//   albedo    RGBA8    rgb = rho (UNORM: 1/255 steps, the lighting reads what is stored)  4 B
//   specular  RGBA8    rgb = rho_s                                                         4 B
//   depth     D32F                                                                        4 B
// Positions are 32-bit so that a scene far from the origin keeps its lighting (fp16 loses
// about 8 units of position at 1e4).
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "scene/scene.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace render {

inline constexpr VkFormat gbuffer_position_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat gbuffer_normal_format = VK_FORMAT_R32G32B32A32_SFLOAT;
inline constexpr VkFormat gbuffer_albedo_format = VK_FORMAT_R8G8B8A8_UNORM;
inline constexpr VkFormat gbuffer_specular_format = VK_FORMAT_R8G8B8A8_UNORM;
inline constexpr VkFormat gbuffer_depth_format = VK_FORMAT_D32_SFLOAT;
inline constexpr int gbuffer_bytes_per_pixel = 16 + 16 + 4 + 4 + 4;

struct GBuffer {
    gpu::Image position, normal, albedo, specular, depth;
    // The colour images in binding order, for barriers and readback.
    std::vector<const gpu::Image*> color_images() const { return {&position, &normal, &albedo, &specular}; }
};

GBuffer create_gbuffer(const gpu::Context& ctx, VkExtent2D extent);

// The scene's triangles in world space (float), one draw per object with its material.
struct SceneGeometry {
    struct Draw {
        uint32_t first_index, index_count;
        shared::GpuMaterial material;
    };
    gpu::Buffer vertices, indices;
    std::vector<Draw> draws;
};

SceneGeometry upload_geometry(const gpu::Context& ctx, const scene::Scene& scene);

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
