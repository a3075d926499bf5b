#include "render/scene_geometry.h"

#include <algorithm>

#include "scene/meshes.h"

namespace render {

std::vector<VkVertexInputAttributeDescription> vertex_attributes() {
    return {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, position)},
            {1, 0, VK_FORMAT_R32G32B32_SFLOAT, offsetof(Vertex, normal)},
            {2, 0, VK_FORMAT_R32G32_SFLOAT, offsetof(Vertex, uv)}};
}

SceneGeometry upload_geometry(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin) {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    SceneGeometry geometry;
    const float white[4] = {1.0f, 1.0f, 1.0f, 1.0f};
    geometry.textures.push_back(gpu::create_texture(ctx, 1, 1, white));
    for (const scene::Texture& t : scene.textures)
        geometry.textures.push_back(gpu::create_texture(ctx, t.width, t.height, t.rgba.data()));
    geometry.sampler = gpu::create_linear_sampler(ctx);
    for (const scene::Object& object : scene.objects) {
        const scene::Mesh mesh = scene::world_mesh(object);
        const auto base = uint32_t(vertices.size());
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            geometry.max_vertex_distance = std::max(geometry.max_vertex_distance, glm::length(mesh.positions[i] - origin));
            const glm::vec3 p(mesh.positions[i] - origin), n(mesh.normals[i]);
            const glm::vec2 uv = i < mesh.uvs.size() ? glm::vec2(mesh.uvs[i]) : glm::vec2(0.0f);
            vertices.push_back({{p.x, p.y, p.z}, {n.x, n.y, n.z}, {uv.x, uv.y}});
        }
        const bool has_texture = object.albedo_texture >= 0 && size_t(object.albedo_texture) < scene.textures.size();
        geometry.textured |= has_texture;
        SceneGeometry::Draw draw{uint32_t(indices.size()),
                                 uint32_t(mesh.indices.size()),
                                 {},
                                 has_texture ? uint32_t(object.albedo_texture + 1) : 0u};
        for (uint32_t index : mesh.indices) indices.push_back(base + index);
        const scene::Material& m = object.material;
        draw.material.albedo = glm::vec4(glm::vec3(m.albedo), 1.0f);
        draw.material.specular_shininess = glm::vec4(glm::vec3(m.specular), float(m.shininess));
        geometry.draws.push_back(draw);
    }
    // Vulkan forbids zero-sized buffers; an empty scene still gets one (unused) element.
    if (vertices.empty()) vertices.push_back({});
    if (indices.empty()) indices.push_back(0);
    // Written once, read by every draw of the G-buffer and forward passes: device-local, through staging.
    geometry.vertices =
        gpu::upload_buffer(ctx, std::move(vertices), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
                           VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT, VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT);
    geometry.indices = gpu::upload_buffer(ctx, std::move(indices), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                          VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT, VK_ACCESS_2_INDEX_READ_BIT);
    return geometry;
}

gpu::Descriptor texture_descriptor(const SceneGeometry& geometry, const SceneGeometry::Draw& draw) {
    return {geometry.sampler.sampler, geometry.textures[draw.texture].view};
}

}  // namespace render
