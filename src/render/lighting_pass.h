// Lighting pass (compute): reads the G-buffer and evaluates shaders/phong.glsl for every light.
#pragma once

#include <vulkan/vulkan.h>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "render/gbuffer_pass.h"
#include "scene/scene.h"

namespace render {

inline constexpr VkFormat lighting_output_format = VK_FORMAT_R32G32B32A32_SFLOAT;

// Every light of the scene in the GpuLight layout: point lights first, then directional ones.
struct LightBuffer {
    gpu::Buffer buffer;
    gpu::BufferView view;  // RGBA32F texels, two per light
    uint32_t count = 0;
};

LightBuffer upload_lights(const gpu::Context& ctx, const scene::Scene& scene);

gpu::Image create_lighting_output(const gpu::Context& ctx, VkExtent2D extent);

class LightingPass {
public:
    explicit LightingPass(const gpu::Context& ctx);
    // Expects the G-buffer written and in GENERAL layout; leaves `output` in GENERAL, written,
    // ready for a copy.
    void record(VkCommandBuffer cmd, const GBuffer& gbuffer, const LightBuffer& lights, const gpu::Buffer& frame_params,
                const gpu::Image& output);

private:
    const gpu::Context& ctx_;
    gpu::Pipeline pipeline_;
};

}  // namespace render
