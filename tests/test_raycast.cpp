// The exact ray-cast scene (the benchmark's ground truth): analytic cases, edge cases (parallel,
// tangent, clipped rays), and a cross-check against the rasterised G-buffer on lavapipe.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/raycast.h"
#include "scene/meshes.h"

namespace {

using glm::dvec3;

// Odd sizes put a pixel centre exactly on the optical axis.
constexpr int size_odd = 33;

scene::Object sphere(dvec3 centre, double radius, dvec3 albedo = dvec3(0.8)) {
    scene::Object o;
    o.kind = scene::MeshKind::sphere;
    o.radius = radius;
    o.translation = centre;
    o.material.albedo = albedo;
    return o;
}

scene::Object plane(double size, dvec3 translation = dvec3(0.0)) {
    scene::Object o;
    o.kind = scene::MeshKind::plane;
    o.size = size;
    o.translation = translation;
    o.material.albedo = dvec3(0.5, 0.6, 0.7);
    return o;
}

// Camera on +z looking at the origin.
scene::Scene head_on_scene() {
    scene::Scene s;
    s.width = size_odd;
    s.height = size_odd;
    s.camera.position = {0.0, 0.0, 5.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.objects = {sphere(dvec3(0.0), 1.0)};
    return s;
}

const model::RayHit& centre(const scene::Scene& s, const std::vector<model::RayHit>& hits) {
    return hits[size_t(s.height / 2) * s.width + s.width / 2];
}

bool finite(dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void expect_all_finite(const std::vector<model::RayHit>& hits) {
    for (const model::RayHit& h : hits) {
        EXPECT_TRUE(finite(h.surface.position) && finite(h.surface.normal) && std::isfinite(h.distance));
    }
}

void expect_close(dvec3 actual, dvec3 expected, double tol) {
    EXPECT_NEAR(actual.x, expected.x, tol);
    EXPECT_NEAR(actual.y, expected.y, tol);
    EXPECT_NEAR(actual.z, expected.z, tol);
}

TEST(Raycast, SphereHeadOnCentreHitsAtExpectedDistanceFacingCamera) {
    const scene::Scene s = head_on_scene();
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    ASSERT_EQ(hits.size(), size_t(s.width) * s.height);
    const model::RayHit& h = centre(s, hits);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.distance, 4.0, 1e-12);
    expect_close(h.surface.position, dvec3(0.0, 0.0, 1.0), 1e-12);
    expect_close(h.surface.normal, dvec3(0.0, 0.0, 1.0), 1e-12);
    EXPECT_EQ(h.surface.albedo, s.objects[0].material.albedo);
    EXPECT_EQ(h.surface.shininess, s.objects[0].material.shininess);
    // Every hit lies on the sphere with the radial normal.
    for (const model::RayHit& r : hits) {
        if (!r.hit) continue;
        EXPECT_NEAR(glm::length(r.surface.position), 1.0, 1e-12);
        expect_close(r.surface.normal, r.surface.position, 1e-12);
        EXPECT_GT(glm::dot(r.surface.normal, s.camera.position - r.surface.position), 0.0);
    }
}

TEST(Raycast, PixelOutsideSilhouetteMisses) {
    const scene::Scene s = head_on_scene();
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    // At distance 5 with a 45 degree fov the image half-height is 5 tan(22.5) = 2.07 > 1: corners miss.
    EXPECT_FALSE(hits.front().hit);
    EXPECT_FALSE(hits.back().hit);
    // The silhouette: a pixel is hit exactly when its ray passes within the radius of the centre.
    // The ray's distance from the centre is 5 sin(angle to the axis); sin = 1/5 at the silhouette.
    int hit_count = 0;
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const double half = std::tan(std::numbers::pi / 8.0);
            const double px = (2.0 * (x + 0.5) / s.width - 1.0) * half, py = (2.0 * (y + 0.5) / s.height - 1.0) * half;
            const double sin_angle = std::sqrt((px * px + py * py) / (1.0 + px * px + py * py));
            const bool expected = 5.0 * sin_angle <= 1.0;
            EXPECT_EQ(hits[size_t(y) * s.width + x].hit, expected) << x << "," << y;
            hit_count += expected ? 1 : 0;
        }
    }
    EXPECT_GT(hit_count, 0);
}

TEST(Raycast, PixelZeroZeroIsTopLeft) {
    // A small sphere up and to the left of the axis shows in the top-left quadrant of the image.
    scene::Scene s = head_on_scene();
    s.objects = {sphere(dvec3(-1.2, 1.2, 0.0), 0.4)};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    int top_left = 0, elsewhere = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
            (x < s.width / 2 && y < s.height / 2 ? top_left : elsewhere) += hits[size_t(y) * s.width + x].hit;
    EXPECT_GT(top_left, 0);
    EXPECT_EQ(elsewhere, 0);
}

TEST(Raycast, PlaneBelowHitsAtYZeroWithNormalUp) {
    scene::Scene s = head_on_scene();
    s.camera.position = {0.0, 3.0, 5.0};
    s.objects = {plane(10.0)};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    const model::RayHit& h = centre(s, hits);
    ASSERT_TRUE(h.hit);
    expect_close(h.surface.position, dvec3(0.0), 1e-12);  // the centre ray goes through the target
    EXPECT_NEAR(h.distance, std::sqrt(34.0), 1e-12);
    int hit_count = 0;
    for (const model::RayHit& r : hits) {
        if (!r.hit) continue;
        ++hit_count;
        EXPECT_EQ(r.surface.position.y, 0.0);
        EXPECT_LE(std::max(std::abs(r.surface.position.x), std::abs(r.surface.position.z)), 5.0);
        expect_close(r.surface.normal, dvec3(0.0, 1.0, 0.0), 1e-15);
        EXPECT_EQ(r.surface.albedo, s.objects[0].material.albedo);
    }
    EXPECT_GT(hit_count, s.width * s.height / 4);
    // The square is finite: the top row's rays pass beyond its far edge.
    EXPECT_FALSE(hits.front().hit);
}

TEST(Raycast, PlaneSeenFromBelowKeepsItsUpNormal) {
    scene::Scene s = head_on_scene();
    s.camera.position = {0.0, -3.0, 5.0};
    s.objects = {plane(10.0)};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);  // outlives the reference into it
    const model::RayHit& h = centre(s, hits);
    ASSERT_TRUE(h.hit);
    expect_close(h.surface.normal, dvec3(0.0, 1.0, 0.0), 1e-15);  // as the rasteriser: the model clamps n.l
}

TEST(Raycast, NearestOfTwoSpheresWinsWhateverTheOrder) {
    scene::Scene s = head_on_scene();
    const scene::Object far_sphere = sphere(dvec3(0.0), 1.0, dvec3(1.0, 0.0, 0.0));
    const scene::Object near_sphere = sphere(dvec3(0.0, 0.0, 2.0), 0.5, dvec3(0.0, 1.0, 0.0));
    for (const auto& objects : {std::vector{far_sphere, near_sphere}, std::vector{near_sphere, far_sphere}}) {
        s.objects = objects;
        const std::vector<model::RayHit> hits = model::raycast_scene(s);
        const model::RayHit& h = centre(s, hits);
        ASSERT_TRUE(h.hit);
        EXPECT_NEAR(h.distance, 2.5, 1e-12);
        EXPECT_EQ(h.surface.albedo, near_sphere.material.albedo);
        // Near the far sphere's silhouette only the far sphere is seen.
        int far_seen = 0;
        for (const model::RayHit& r : hits) far_seen += r.hit && r.surface.albedo == far_sphere.material.albedo;
        EXPECT_GT(far_seen, 0);
    }
}

TEST(Raycast, EllipsoidNormalIsPerpendicularToTheSurface) {
    scene::Scene s = head_on_scene();
    s.width = s.height = 65;
    scene::Object e = sphere(dvec3(0.3, -0.2, 0.0), 1.0);
    e.scale = {1.6, 0.5, 1.0};
    e.rotation_deg = {20.0, 35.0, -15.0};
    s.objects = {e};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    const glm::dmat4 to_world = scene::object_to_world(e);
    const glm::dmat4 to_object = glm::inverse(to_world);
    const auto world = [&](dvec3 p) { return dvec3(to_world * glm::dvec4(p, 1.0)); };

    int checked = 0;
    double max_dot = 0.0, max_naive_dot = 0.0;
    for (const model::RayHit& h : hits) {
        if (!h.hit) continue;
        ++checked;
        const dvec3 p = dvec3(to_object * glm::dvec4(h.surface.position, 1.0));
        EXPECT_NEAR(glm::length(p), 1.0, 1e-12);  // on the ellipsoid
        EXPECT_NEAR(glm::length(h.surface.normal), 1.0, 1e-12);
        // Two tangent directions by central differences along great circles through p: O(eps^2) error.
        const dvec3 a = glm::normalize(glm::cross(p, std::abs(p.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0)));
        const dvec3 b = glm::cross(p, a);
        constexpr double eps = 1e-5;
        for (dvec3 dir : {a, b}) {
            const dvec3 tangent = world(glm::normalize(p + eps * dir)) - world(glm::normalize(p - eps * dir));
            max_dot = std::max(max_dot, std::abs(glm::dot(h.surface.normal, glm::normalize(tangent))));
            // The object normal transformed like a position is not perpendicular under non-uniform scale.
            const dvec3 naive = glm::normalize(glm::dmat3(to_world) * p);
            max_naive_dot = std::max(max_naive_dot, std::abs(glm::dot(naive, glm::normalize(tangent))));
        }
        EXPECT_GT(glm::dot(h.surface.normal, s.camera.position - h.surface.position), 0.0);  // outward, seen side
    }
    std::printf("ellipsoid: %d hits, max |n.t| %.3g (naive M n: %.3g)\n", checked, max_dot, max_naive_dot);
    EXPECT_GT(checked, 100);
    EXPECT_LT(max_dot, 1e-8);
    EXPECT_GT(max_naive_dot, 0.1);  // the test can tell the right transform from the wrong one
}

TEST(Raycast, RaysParallelToAPlaneMissWithoutNaN) {
    // The camera lies in the plane's plane: every ray is parallel to it or leaves it at t = 0.
    for (double height : {0.0, 1.25}) {
        scene::Scene s = head_on_scene();
        s.camera.position = {0.0, height, 5.0};
        s.camera.target = {0.0, height, 0.0};
        s.objects = {plane(10.0, dvec3(0.0, height, 0.0))};
        const std::vector<model::RayHit> hits = model::raycast_scene(s);
        expect_all_finite(hits);
        for (const model::RayHit& h : hits) EXPECT_FALSE(h.hit);
    }
    // A plane turned edge-on: the centre ray runs along its surface.
    scene::Scene s = head_on_scene();
    scene::Object p = plane(4.0);
    p.rotation_deg = {0.0, 0.0, 90.0};  // +y -> -x: the plane x = 0, containing the optical axis
    s.objects = {p};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    expect_all_finite(hits);
    EXPECT_FALSE(centre(s, hits).hit);
}

TEST(Raycast, TangentRayIsFinite) {
    // The optical axis grazes the sphere at the origin: the discriminant is 0 up to rounding.
    scene::Scene s = head_on_scene();
    s.objects = {sphere(dvec3(1.0, 0.0, 0.0), 1.0)};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    expect_all_finite(hits);
    const model::RayHit& h = centre(s, hits);
    if (h.hit) {
        EXPECT_NEAR(h.distance, 5.0, 1e-6);
        EXPECT_NEAR(h.surface.normal.x, -1.0, 1e-6);
    }
}

TEST(Raycast, NearAndFarClipLikeTheDepthRange) {
    scene::Scene s = head_on_scene();  // sphere surface at depths 4 (front) and 6 (back) on the axis
    s.camera.near_plane = 4.5;         // cuts the front: the inside of the back is seen, outward normal
    model::RayHit h = centre(s, model::raycast_scene(s));
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.distance, 6.0, 1e-12);
    expect_close(h.surface.normal, dvec3(0.0, 0.0, -1.0), 1e-12);

    s.camera.near_plane = 6.5;  // beyond the whole sphere
    EXPECT_FALSE(centre(s, model::raycast_scene(s)).hit);

    s.camera.near_plane = 0.1;
    s.camera.far_plane = 3.9;  // before the sphere
    EXPECT_FALSE(centre(s, model::raycast_scene(s)).hit);

    s.camera.far_plane = 4.1;
    h = centre(s, model::raycast_scene(s));
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.distance, 4.0, 1e-12);

    // Clipping is on view depth, not ray length: off-axis, depth 4.05 sits at a ray length > 4.05.
    s.camera.far_plane = 4.05;
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    const glm::dvec3 forward(0.0, 0.0, -1.0);
    for (const model::RayHit& r : hits) {
        if (r.hit) {
            EXPECT_LE(glm::dot(r.surface.position - s.camera.position, forward), 4.05 + 1e-12);
        }
    }
}

TEST(Raycast, CameraInsideSphereSeesItsInside) {
    scene::Scene s = head_on_scene();
    s.objects = {sphere(dvec3(0.0, 0.0, 5.0), 2.0)};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    for (const model::RayHit& h : hits) {
        ASSERT_TRUE(h.hit);
        EXPECT_NEAR(h.distance, 2.0, 1e-12);
    }
}

TEST(Raycast, ZeroScaleObjectIsSkipped) {
    scene::Scene s = head_on_scene();
    s.objects[0].scale = {1.0, 0.0, 1.0};
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    expect_all_finite(hits);
    for (const model::RayHit& h : hits) EXPECT_FALSE(h.hit);
}

TEST(Raycast, ShadeExactUsesTheModelAndTheBackground) {
    scene::Scene s = head_on_scene();
    s.background = {0.1, 0.2, 0.3};
    s.point_lights.push_back({{2.0, 2.0, 4.0}, {3.0, 3.0, 3.0}, std::nullopt});
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    std::vector<glm::dvec4> image = model::shade_exact(s, hits);
    ASSERT_EQ(image.size(), hits.size());
    for (size_t i = 0; i < hits.size(); ++i) {
        if (hits[i].hit) {
            EXPECT_EQ(image[i], glm::dvec4(model::shade(hits[i].surface, s), 1.0));
        } else {
            EXPECT_EQ(image[i], glm::dvec4(s.background, 0.0));
        }
    }
    s.fog = {true, 1.0, 6.0, {0.7, 0.7, 0.7}};
    image = model::shade_exact(s, hits);
    EXPECT_EQ(image.front(), glm::dvec4(s.fog.color, 0.0));
    s.width += 1;
    EXPECT_THROW(model::shade_exact(s, hits), std::invalid_argument);
}

// The rasterised G-buffer of a finely tessellated sphere on a plane against the exact scene.
class RaycastVsRaster : public test_support::GpuTest {};

TEST_F(RaycastVsRaster, GBufferPositionsMatchTheExactSurfaces) {
    constexpr int segments = 256;
    scene::Scene s = test_support::small_scene(192, 128);
    const scene::Object* ball = nullptr;
    for (scene::Object& o : s.objects) {
        if (o.kind == scene::MeshKind::sphere) {
            o.tessellation = segments;
            ball = &o;
        }
    }
    ASSERT_NE(ball, nullptr);
    const render::Frame frame = test_support::gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    ASSERT_EQ(frame.gbuffer.position.size(), hits.size());

    // The UV sphere's vertices lie on the sphere; its triangles span at most 2 pi / segments of arc
    // along each grid direction, so the largest (diagonal) edge spans sqrt(2) 2 pi / segments and a
    // triangle's circumradius is at most half that: every triangle point lies within
    // r (1 - cos(sqrt(2) pi / segments)) of the sphere, radially. Along the view ray the gap is that
    // divided by cos(incidence), which is 2 on average over a sphere's projected disc.
    const double r = ball->radius;
    const double chord = r * (1.0 - std::cos(std::numbers::pi / segments));
    const double radial_bound = r * (1.0 - std::cos(std::sqrt(2.0) * std::numbers::pi / segments));
    const double float_slack = 1e-5;  // float positions of magnitude ~5: a few ulps (4.8e-7 each)

    int both = 0, coverage_mismatch = 0, object_mismatch = 0, sphere_pixels = 0, plane_pixels = 0;
    double sphere_sum = 0, sphere_max = 0, radial_max = 0, plane_max = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
        const glm::vec4& g = frame.gbuffer.position[i];
        const bool raster = g.w > 0.0f;
        if (raster != hits[i].hit) {
            ++coverage_mismatch;
            continue;
        }
        if (!raster) continue;
        ++both;
        // Which object the rasteriser drew: its albedo (the two materials differ by far more than
        // the G-buffer's 16-bit quantisation).
        const dvec3 albedo_gap = glm::abs(dvec3(frame.gbuffer.albedo[i]) - hits[i].surface.albedo);
        if (std::max({albedo_gap.x, albedo_gap.y, albedo_gap.z}) > 1.0 / 255.0) {
            ++object_mismatch;
            continue;
        }
        const dvec3 p = frame.gbuffer.world_position(i);
        const double d = glm::length(p - hits[i].surface.position);
        if (hits[i].surface.albedo == ball->material.albedo) {
            ++sphere_pixels;
            sphere_sum += d;
            sphere_max = std::max(sphere_max, d);
            radial_max = std::max(radial_max, r - glm::length(p - ball->translation));
        } else {
            ++plane_pixels;
            plane_max = std::max(plane_max, d);
        }
    }
    const double sphere_mean = sphere_pixels > 0 ? sphere_sum / sphere_pixels : 0.0;
    const int pixels = s.width * s.height;
    std::printf(
        "raster vs exact (%dx%d, %d segments): %d px both covered, %d coverage + %d object mismatches (%.3f%%)\n"
        "  sphere: %d px, mean gap %.3g, max gap %.3g, max radial %.3g (chord r(1-cos(pi/n)) %.3g, "
        "radial bound %.3g)\n  plane: %d px, max gap %.3g\n",
        s.width, s.height, segments, both, coverage_mismatch, object_mismatch,
        100.0 * (coverage_mismatch + object_mismatch) / pixels, sphere_pixels, sphere_mean, sphere_max, radial_max, chord,
        radial_bound, plane_pixels, plane_max);

    EXPECT_GT(sphere_pixels, pixels / 20);
    EXPECT_GT(plane_pixels, pixels / 20);
    // Silhouettes differ by at most the radial bound (1.5e-4 here, ~0.005 of a 0.032-unit pixel), so
    // only a pixel or two of the ~200 along the sphere's outline falls between them (2 measured);
    // the plane's edges are exact in both.
    EXPECT_LT(coverage_mismatch + object_mismatch, pixels / 50);
    EXPECT_LE(radial_max, radial_bound + float_slack);
    EXPECT_LE(sphere_mean, 2.0 * radial_bound + float_slack);
    EXPECT_LE(plane_max, float_slack);  // flat: only float rounding
}

}  // namespace
