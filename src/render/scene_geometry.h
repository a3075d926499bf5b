// The scene's triangles, in world space, on the GPU: shared by the G-buffer and forward passes.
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

// Positions and normals are transformed to world space on the CPU in double precision, made
// camera-relative, and rounded once to float.
struct Vertex {
    float position[3];
    float normal[3];
    float uv[2];
};

std::vector<VkVertexInputAttributeDescription> vertex_attributes();

// The scene's triangles (camera-relative, float), one draw per object with its material and
// albedo texture; textures[0] is a 1x1 white texture for the objects without one.
struct SceneGeometry {
    struct Draw {
        uint32_t first_index, index_count;
        shared::GpuMaterial material;
        uint32_t texture;  // index into `textures`
    };
    gpu::Buffer vertices, indices;
    std::vector<Draw> draws;
    std::vector<gpu::Image> textures;
    gpu::Sampler sampler;
    bool textured = false;  // some object has a texture of its own: SPEC_ALBEDO_TEXTURE
    // Whether an fp16 G-buffer can hold the scene (render/gbuffer_pass.h): every surface point
    // lies within its triangle's vertices, so no farther from the camera than this.
    double max_vertex_distance = 0.0;
};

// Vertices relative to `origin` (the camera), subtracted in double before the rounding to float.
SceneGeometry upload_geometry(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin);

// `draw`'s albedo texture with the scene's sampler, for a combined image sampler binding.
gpu::Descriptor texture_descriptor(const SceneGeometry& geometry, const SceneGeometry::Draw& draw);

}  // namespace render
