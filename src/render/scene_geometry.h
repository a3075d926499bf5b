// The scene's triangles, in world space, on the GPU: shared by the G-buffer and forward passes.
#pragma once

#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/resources.h"
#include "scene/scene.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace render {

// Positions and normals are transformed to world space on the CPU in double precision, made
// camera-relative, and rounded once to float.
struct Vertex {
    float position[3];
    float normal[3];
};

std::vector<VkVertexInputAttributeDescription> vertex_attributes();

// The scene's triangles in world space (float), one draw per object with its material.
struct SceneGeometry {
    struct Draw {
        uint32_t first_index, index_count;
        shared::GpuMaterial material;
    };
    gpu::Buffer vertices, indices;
    std::vector<Draw> draws;
};

// Vertices relative to `origin` (the camera), subtracted in double before the rounding to float.
SceneGeometry upload_geometry(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin);

}  // namespace render
