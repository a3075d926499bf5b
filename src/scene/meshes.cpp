#include "scene/meshes.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

namespace scene {

Mesh make_uv_sphere(int segments) {
    segments = std::max(segments, 3);
    const int rings = std::max(segments / 2, 2);
    Mesh mesh;
    // A seam column (j == segments) duplicates j == 0 so that every quad has its own corners.
    for (int i = 0; i <= rings; ++i) {
        const double phi = std::numbers::pi * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const double theta = 2.0 * std::numbers::pi * j / segments;
            const glm::dvec3 p(std::sin(phi) * std::cos(theta), std::cos(phi), -std::sin(phi) * std::sin(theta));
            mesh.positions.push_back(p);
            mesh.normals.push_back(p);
            mesh.uvs.emplace_back(double(j) / segments, double(i) / rings);
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            // Counter-clockwise seen from outside; the pole rows have one triangle per quad.
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
            if (i != rings - 1) mesh.indices.insert(mesh.indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
        }
    }
    return mesh;
}

Mesh make_plane_grid(int quads) {
    quads = std::max(quads, 1);
    Mesh mesh;
    for (int i = 0; i <= quads; ++i) {
        for (int j = 0; j <= quads; ++j) {
            mesh.positions.emplace_back(double(j) / quads - 0.5, 0.0, double(i) / quads - 0.5);
            mesh.uvs.emplace_back(double(j) / quads, double(i) / quads);
            mesh.normals.emplace_back(0.0, 1.0, 0.0);
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (quads + 1) + j); };
    for (int i = 0; i < quads; ++i) {
        for (int j = 0; j < quads; ++j) {
            mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    return mesh;
}

glm::dmat4 object_to_world(const Object& object) {
    if (object.matrix) return *object.matrix;
    const double extent = object.kind == MeshKind::sphere  ? object.radius
                          : object.kind == MeshKind::plane ? object.size
                                                           : 1.0;
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), object.translation);
    m = glm::rotate(m, glm::radians(object.rotation_deg.z), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(object.rotation_deg.y), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(object.rotation_deg.x), glm::dvec3(1, 0, 0));
    return glm::scale(m, object.scale * extent);
}

Mesh world_mesh(const Object& object) {
    Mesh mesh;
    switch (object.kind) {
        case MeshKind::sphere: mesh = make_uv_sphere(object.tessellation); break;
        case MeshKind::plane: mesh = make_plane_grid(object.tessellation); break;
        case MeshKind::triangles:
            if (object.mesh) mesh = {object.mesh->positions, object.mesh->normals, object.mesh->indices, object.mesh->uvs};
            break;
    }
    const glm::dmat4 to_world = object_to_world(object);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(to_world)));
    for (auto& p : mesh.positions) p = glm::dvec3(to_world * glm::dvec4(p, 1.0));
    for (auto& n : mesh.normals) {
        // A zero normal stays zero (docs/model.md: no direction to light, ambient only);
        // glm::normalize would make it 0/0 = NaN and hand the GPU a NaN to interpolate.
        const glm::dvec3 t = normal_matrix * n;
        const double length = glm::length(t);
        n = length > 0.0 && std::isfinite(length) ? t / length : glm::dvec3(0.0);
    }
    return mesh;
}

}  // namespace scene
