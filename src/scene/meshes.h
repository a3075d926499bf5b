// Procedural meshes with a tessellation level, and their placement in the world.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace scene {

// An indexed triangle mesh. Normals are those of the exact surface (a sphere's radial direction),
// so tessellation changes only where the surface is sampled, as in the lecture.
struct Mesh {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
    std::vector<std::uint32_t> indices;  // three per triangle
    std::vector<glm::dvec2> uvs;         // texture coordinates; empty when there are none
};

// UV sphere of unit radius: `segments` around the y axis, segments/2 (at least 2) rings.
Mesh make_uv_sphere(int segments);

// Square [-1/2, 1/2]^2 in the xz plane, normal +y, `quads` quads per edge.
Mesh make_plane_grid(int quads);

// Object-to-world matrix: Object::matrix when set, else translation * rotation (X, then Y, then Z)
// * scale (radius or size folded in).
glm::dmat4 object_to_world(const Object& object);

// The object's mesh, in world space (positions and normals transformed in double precision).
Mesh world_mesh(const Object& object);

}  // namespace scene
