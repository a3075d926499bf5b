// The scene's lights on the GPU, as the culling, lighting and forward passes read them.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "scene/scene.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace render {

// Every light of the scene in the GpuLight layout: point lights first, then directional ones.
struct LightBuffer {
    gpu::Buffer buffer;
    gpu::BufferView view;  // RGBA32F texels, two per light
    uint32_t count = 0;
};

// GpuLight::color_type.w of a point light: LIGHT_POINT, or LIGHT_ORIENTED + its normal's code.
float point_light_type(const scene::PointLight& light);

// Point lights relative to `origin` (the camera), like the geometry.
LightBuffer upload_lights(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin);

// The ranges of at most LIGHTS_PER_DISPATCH lists entries that a pass looping over `count` lights
// (or over lists of up to `count`) is split into, one dispatch or draw each: llvmpipe's loop
// limit. At least one range, also for no lights (it still writes the ambient term and fog).
std::vector<shared::LightRange> light_ranges(uint32_t count);

}  // namespace render
