// The scene's lights on the GPU, as the culling, lighting and forward passes read them.
#pragma once

#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "scene/scene.h"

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

// Point lights relative to `origin` (the camera), like the geometry.
LightBuffer upload_lights(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin);

}  // namespace render
