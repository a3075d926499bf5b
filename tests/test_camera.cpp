// The camera from first principles. The rasteriser and the ray-cast truth share scene/camera.cpp,
// so a bug there (a wrong aspect ratio, a lost y flip) passes every comparison of one with the
// other: these tests check both against numbers worked out by hand instead, on a non-square image
// with a camera away from the origin.
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/raycast.h"
#include "scene/camera.h"

namespace {

using glm::dvec3;
using glm::dvec4;

// fov_y 90 degrees (tan 45 = 1), an image twice as wide as high, camera at (1, 2, 3) looking down
// -z, with an up vector that is not unit length (the API does not promise one).
scene::Camera off_centre_camera() {
    scene::Camera c;
    c.position = {1.0, 2.0, 3.0};
    c.target = {1.0, 2.0, 0.0};
    c.up = {0.0, 5.0, 0.0};
    c.fov_y_deg = 90.0;
    c.near_plane = 1.0;
    c.far_plane = 3.0;
    return c;
}

// Catches: aspect ratio inverted or ignored, the Vulkan y flip lost, near/far swapped, the view
// matrix not centred on the camera. World (3, 3, 1) is view (2, 1, -2): 2 right, 1 up, 2 ahead.
// x_ndc = x / (aspect tan(fov/2) d) = 2 / (2 * 1 * 2) = 0.5; y_ndc = -y / (tan(fov/2) d) = -0.5
// (Vulkan's y points down); depth in [0, 1]: far (d - near) / (d (far - near)) = 3 * 1 / 4 = 0.75.
TEST(Camera, ProjectionByHandOnANonSquareImage) {
    const scene::Camera c = off_centre_camera();
    const dvec4 view = scene::view_matrix(c) * dvec4(3.0, 3.0, 1.0, 1.0);
    EXPECT_NEAR(view.x, 2.0, 1e-12);
    EXPECT_NEAR(view.y, 1.0, 1e-12);
    EXPECT_NEAR(view.z, -2.0, 1e-12);
    const dvec4 clip = scene::projection_matrix(c, 200, 100) * view;
    EXPECT_NEAR(clip.x / clip.w, 0.5, 1e-12);
    EXPECT_NEAR(clip.y / clip.w, -0.5, 1e-12);
    EXPECT_NEAR(clip.z / clip.w, 0.75, 1e-12);
    EXPECT_NEAR(clip.w, 2.0, 1e-12);
}

// The scene of the two tests below: a large square facing the camera (the plane turned +y -> +z)
// in z = 0, 3 units ahead, on an 8x4 image. The ray through pixel (x, y)'s centre has
// x_ndc = 2 (x + 0.5) / 8 - 1 and y_ndc = 2 (y + 0.5) / 4 - 1, and it meets the square at
// (1 + 3 * aspect * x_ndc, 2 - 3 * y_ndc, 0) with aspect = 2: the first row is the top (largest y).
scene::Scene square_facing_camera() {
    scene::Scene s;
    s.width = 8;
    s.height = 4;
    s.camera = off_centre_camera();
    s.camera.far_plane = 10.0;
    scene::Object wall;
    wall.kind = scene::MeshKind::plane;
    wall.size = 100.0;
    wall.tessellation = 2;
    wall.rotation_deg = {90.0, 0.0, 0.0};
    s.objects = {wall};
    s.point_lights = {{{1.0, 2.0, 2.0}, {1.0, 1.0, 1.0}, std::nullopt}};
    return s;
}

dvec3 expected_hit(const scene::Scene& s, int x, int y) {
    const double x_ndc = 2.0 * (x + 0.5) / s.width - 1.0, y_ndc = 2.0 * (y + 0.5) / s.height - 1.0;
    return {1.0 + 3.0 * 2.0 * x_ndc, 2.0 - 3.0 * y_ndc, 0.0};
}

// Catches, in the ray-cast truth: the aspect ratio (shared with the rasteriser), the pixel centre
// mapped with the wrong edge length, the image upside down.
TEST(Camera, RayCastHitsByHand) {
    const scene::Scene s = square_facing_camera();
    const std::vector<model::RayHit> hits = model::raycast_scene(s);
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const model::RayHit& h = hits[size_t(y) * s.width + x];
            ASSERT_TRUE(h.hit) << x << "," << y;
            const dvec3 want = expected_hit(s, x, y);
            EXPECT_NEAR(glm::length(h.surface.position - want), 0.0, 1e-9) << x << "," << y;
            EXPECT_NEAR(h.distance, glm::length(want - s.camera.position), 1e-9);
        }
    }
    EXPECT_NEAR(hits[7].surface.position.x, 6.25, 1e-9);  // top-right pixel: x_ndc 0.875, y_ndc -0.75
    EXPECT_NEAR(hits[7].surface.position.y, 4.25, 1e-9);
}

class CameraRaster : public test_support::GpuTest {};

// Catches, in the rasteriser: the same, plus a wrong view-projection upload. The square is flat,
// so the G-buffer positions are exact up to float: camera-relative coordinates below 10, whose
// rounding and interpolation stay under 1e-4 (a pixel here is 1.5 units wide).
TEST_F(CameraRaster, GBufferPositionsByHand) {
    const scene::Scene s = square_facing_camera();
    const render::Frame frame = test_support::gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    for (int y = 0; y < s.height; ++y) {
        for (int x = 0; x < s.width; ++x) {
            const size_t i = size_t(y) * s.width + x;
            ASSERT_EQ(frame.gbuffer.position[i].w, 1.0f) << x << "," << y;
            EXPECT_NEAR(glm::length(frame.gbuffer.world_position(i) - expected_hit(s, x, y)), 0.0, 1e-4) << x << "," << y;
        }
    }
}

}  // namespace
