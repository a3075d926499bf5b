// The failure-case suite (docs/failure-cases.md).
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "scene/meshes.h"

using glm::dvec3;

namespace {

// Catches: world_mesh normalising a zero vertex normal into NaN (glm::normalize of a zero vector is
// 0/0). The model and the shaders read a zero normal as "no direction: ambient only"
// (docs/model.md), and the GPU got NaN instead, kept off the image only by the IEEE comparison in
// usable_normal (Vulkan lets an implementation not preserve NaN, where that would not hold).
TEST(FailureCasesMesh, ZeroVertexNormalsStayZeroInWorldSpace) {
    auto mesh = std::make_shared<scene::TriangleMesh>();
    mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
    mesh->normals = {{0, 0, 0}, {0, 2, 0}, {0, 1, 0}};
    mesh->indices = {0, 1, 2};
    scene::Object o;
    o.kind = scene::MeshKind::triangles;
    o.mesh = mesh;
    o.rotation_deg = {10.0, 20.0, 30.0};
    o.scale = {1.0, 3.0, 0.5};
    const scene::Mesh world = scene::world_mesh(o);
    ASSERT_EQ(world.normals.size(), 3u);
    EXPECT_EQ(world.normals[0], dvec3(0.0));
    for (int v : {1, 2}) {
        EXPECT_TRUE(std::isfinite(world.normals[v].x) && std::isfinite(world.normals[v].y) && std::isfinite(world.normals[v].z));
        EXPECT_NEAR(glm::length(world.normals[v]), 1.0, 1e-12);
    }
}

}  // namespace
