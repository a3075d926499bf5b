// Transforms the other tests leave alone: non-uniform scale (normals need the inverse transpose),
// a scene far from the origin with the camera off the float grid, directions that are not unit
// length handed in through the C++ API. Each is checked against the exact geometry or the model.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/raycast.h"
#include "scene/meshes.h"

namespace {

using glm::dvec3;
using test_support::gpu;

scene::Object ellipsoid(int tessellation) {
    scene::Object e;
    e.kind = scene::MeshKind::sphere;
    e.tessellation = tessellation;
    e.translation = {1.0, 2.0, 3.0};
    e.scale = {2.0, 0.5, 1.0};
    e.material = {{0.8, 0.3, 0.2}, {1.0, 1.0, 1.0}, 16.0};
    return e;
}

// Catches: mesh normals transformed like positions (M n) instead of by the inverse transpose.
// The surface (x/2)^2 + (y/0.5)^2 + z^2 = 1 about t has the gradient ((p-t).x/4, (p-t).y/0.25,
// (p-t).z) as its normal: by hand, no matrix involved. M n is off by up to 60 degrees here.
TEST(Transforms, NonUniformScaleMeshNormalsAreTheEllipsoidGradient) {
    const scene::Object e = ellipsoid(16);
    const scene::Mesh m = scene::world_mesh(e);
    ASSERT_FALSE(m.positions.empty());
    double worst = 0.0;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const dvec3 q = m.positions[i] - e.translation;
        EXPECT_NEAR(q.x * q.x / 4.0 + q.y * q.y / 0.25 + q.z * q.z, 1.0, 1e-12);  // on the surface
        const dvec3 gradient = glm::normalize(dvec3(q.x / 4.0, q.y / 0.25, q.z));
        worst = std::max(worst, glm::length(m.normals[i] - gradient));
    }
    EXPECT_LT(worst, 1e-12);
}

class TransformsGpu : public test_support::GpuTest {};

// Catches: the same bug on the GPU path (G-buffer normals against the exact ray-cast normals,
// themselves checked against the surface in test_raycast.cpp). The bound comes from the mesh: an
// interpolated normal lies within the cone of its triangle's vertex normals, which hold the exact
// normals of that patch, so it is off by at most the widest angle between two vertex normals of
// one triangle (plus float rounding).
TEST_F(TransformsGpu, NonUniformScaleGBufferNormalsMatchTheExactSurface) {
    scene::Scene s = test_support::small_scene(96, 64);
    s.camera.position = {1.5, 3.5, 7.0};
    s.camera.target = {1.0, 2.0, 3.0};
    s.objects = {ellipsoid(96)};
    const scene::Mesh m = scene::world_mesh(s.objects[0]);
    double cone = 0.0;
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
        for (int a = 0; a < 3; ++a) {
            const dvec3 na = m.normals[m.indices[t + a]], nb = m.normals[m.indices[t + (a + 1) % 3]];
            cone = std::max(cone, std::acos(std::clamp(glm::dot(na, nb), -1.0, 1.0)));
        }
    const render::Frame frame = gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    int compared = 0;
    double worst = 0.0;
    for (size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].hit || frame.gbuffer.position[i].w == 0.0f) continue;  // silhouette pixels
        ++compared;
        const dvec3 n = glm::normalize(dvec3(frame.gbuffer.normal[i]));
        worst = std::max(worst, std::acos(std::clamp(glm::dot(n, hits[i].surface.normal), -1.0, 1.0)));
    }
    std::printf("ellipsoid normals: %d px, worst %.4f rad, vertex-normal cone %.4f rad\n", compared, worst, cone);
    EXPECT_GT(compared, 500);
    EXPECT_LE(worst, cone + 1e-3);
}

// The small scene moved 10^4 units away, to coordinates that float cannot hold (its spacing there
// is 2^-10 = 0.00098), with the camera off that grid too. Rounded before the camera is subtracted,
// every vertex with the same fraction moves by the same amount: a shift along a level floor would
// leave it the same plane, so the floor is tilted (20 degrees about z, 10 about x) to make any
// shift move it off its exact position.
scene::Scene far_scene() {
    const dvec3 offset(10000.3, 0.0, -10000.7);
    scene::Scene s = test_support::small_scene(64, 48);
    s.camera.position += offset + dvec3(0.0123, 0.0, 0.0456);
    s.camera.target += offset;
    s.objects[0].rotation_deg = {10.0, 0.0, 20.0};
    for (scene::Object& o : s.objects) o.translation += offset;
    for (scene::PointLight& l : s.point_lights) l.position += offset;
    s.point_lights.push_back({offset + dvec3(-1.3, 1.7, 1.1), {2.0, 1.5, 1.0}, std::nullopt});
    return s;
}

// Catches: vertex positions rounded to float before the camera is subtracted (an error of up to
// 4.9e-4, half the float spacing at 10^4; here a shift of about 4e-4 in x and 3e-4 in z, which
// the tilt turns into 1e-4 off the surface). Done right, the GPU only rounds camera-relative
// coordinates below 16 (ulp 1.9e-6): the flat floor's positions then match the exact surface to
// 1e-5 (a few ulps through rasterisation), as at the origin (test_raycast.cpp).
TEST_F(TransformsGpu, FarFromTheOriginFloorPositionsMatchTheExactSurface) {
    const scene::Scene s = far_scene();
    const render::Frame frame = gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    const dvec3 floor_albedo = s.objects[0].material.albedo;
    int compared = 0;
    double worst = 0.0;
    for (size_t i = 0; i < hits.size(); ++i) {
        if (!hits[i].hit || frame.gbuffer.position[i].w == 0.0f || hits[i].surface.albedo != floor_albedo) continue;
        const dvec3 albedo_gap = glm::abs(dvec3(frame.gbuffer.albedo[i]) - floor_albedo);
        if (std::max({albedo_gap.x, albedo_gap.y, albedo_gap.z}) > 1.0 / 255.0) continue;  // the sphere's edge
        ++compared;
        worst = std::max(worst, glm::length(frame.gbuffer.world_position(i) - hits[i].surface.position));
    }
    std::printf("far floor: %d px, worst gap %.3g\n", compared, worst);
    EXPECT_GT(compared, 500);
    EXPECT_LE(worst, 1e-5);
}

double tolerance(const scene::Scene& scene) {  // as in test_deferred_vs_model.cpp, which derives it
    double m_max = 0.0;
    for (const scene::Object& o : scene.objects) m_max = std::max(m_max, o.material.shininess);
    return std::ldexp(1.0, -16) + m_max * std::ldexp(1.0, -22);
}

void expect_both_lighting_methods_match_model(const scene::Scene& s) {
    const scene::PreparedScene prepared = scene::prepare(s);
    for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
        SCOPED_TRACE(render::method_name(method));
        const render::Frame frame = gpu().renderer->render(prepared, {method});
        const test_support::Comparison c = test_support::compare_with_model(frame, prepared);
        std::printf("%s: relative error %.3g (tolerance %.3g)\n", render::method_name(method).c_str(), c.max_relative_error,
                    tolerance(s));
        EXPECT_EQ(c.non_finite, 0);
        EXPECT_GT(c.covered_pixels, 0);
        EXPECT_LE(c.max_relative_error, tolerance(s));
    }
}

// Catches: light positions rounded to float before the camera is subtracted: off by up to 4.9e-4
// at distances of about 3, which changes 1/r^2 by about 3e-4 of itself, 20x the tolerance.
TEST_F(TransformsGpu, FarFromTheOriginLightingMatchesTheModel) { expect_both_lighting_methods_match_model(far_scene()); }

// Catches: a directional light's direction uploaded without normalising it (the struct asks for a
// unit vector; the C++ API does not enforce one, and the model normalises), nor the camera's up.
TEST_F(TransformsGpu, DirectionsThatAreNotUnitLength) {
    scene::Scene s = test_support::small_scene();
    s.camera.up = {0.0, 4.0, 0.0};
    s.point_lights[0].color = {1.0, 1.0, 1.0};
    s.directional_lights = {{{0.0, -2.5, -1.0}, {0.6, 0.5, 0.4}}, {{0.3, -0.2, 0.1}, {0.3, 0.3, 0.3}}};
    expect_both_lighting_methods_match_model(s);
}

}  // namespace
