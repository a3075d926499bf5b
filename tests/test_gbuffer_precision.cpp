// The fp16 G-buffer: half floats end at 65504, and a camera-relative position beyond that would
// saturate without a word. The renderer decides before rendering, from how far the scene reaches
// from the camera, and falls back to fp32 where fp16 could not hold it (render/gbuffer_pass.h).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_support.h"

namespace {

using test_support::gpu;

class GBufferPrecision : public test_support::GpuTest {};

// One sphere of radius 3000 whose nearest point is `distance` from the camera, lit from beside it.
scene::Scene far_sphere(double distance) {
    scene::Scene s = test_support::small_scene(64, 48);
    const double radius = 3000.0, centre = distance + radius;
    scene::Object sphere = s.objects[1];
    sphere.radius = radius;
    sphere.translation = {0.0, 0.0, -centre};
    s.objects = {sphere};
    s.camera.position = {0.0, 0.0, 0.0};
    s.camera.target = sphere.translation;
    s.camera.fov_y_deg = 2.5 * std::atan(radius / centre) * 180.0 / 3.141592653589793;
    s.camera.near_plane = 100.0;
    s.camera.far_plane = 2.0 * centre;
    s.point_lights = {{{5000.0, 5000.0, -centre + 5000.0}, {1e8, 1e8, 1e8}, std::nullopt}};
    return s;
}

double max_relative_difference(const render::Frame& a, const render::Frame& b) {
    double peak = 0.0, diff = 0.0;
    for (size_t i = 0; i < a.color.size(); ++i) {
        if (!std::isfinite(a.color[i])) return INFINITY;
        peak = std::max(peak, double(b.color[i]));
        diff = std::max(diff, std::abs(double(a.color[i]) - double(b.color[i])));
    }
    return diff / peak;
}

TEST_F(GBufferPrecision, SceneBeyondHalfFloatRangeFallsBackToFp32) {
    // Every surface point is more than 65504 from the camera: in fp16 all positions saturate.
    const scene::PreparedScene s = scene::prepare(far_sphere(70000.0));
    render::RenderOptions fp16;
    fp16.gbuffer_fp16 = true;
    for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
        SCOPED_TRACE(render::method_name(method));
        fp16.method = method;
        const render::Frame requested = gpu().renderer->render(s, fp16);
        const render::Frame exact = gpu().renderer->render(s, {method});
        EXPECT_GT(exact.stats.covered_pixels, 500u);
        EXPECT_EQ(max_relative_difference(requested, exact), 0.0);  // the same fp32 render
        EXPECT_FALSE(requested.gbuffer_fp16);
        EXPECT_TRUE(requested.gbuffer_fp16_requested);
        EXPECT_NE(requested.gbuffer_fallback.find("65504"), std::string::npos) << requested.gbuffer_fallback;
    }
}

TEST_F(GBufferPrecision, TheLimitIsHalfTheLargestHalfFloat) {
    // The farthest vertex decides: the sphere's far side is 6000 beyond its near side.
    render::RenderOptions fp16;
    fp16.gbuffer_fp16 = true;
    const render::Frame inside = gpu().renderer->render(scene::prepare(far_sphere(32000.0 - 6000.0)), fp16);
    EXPECT_TRUE(inside.gbuffer_fp16);
    EXPECT_EQ(inside.gbuffer_fallback, "");
    const render::Frame beyond = gpu().renderer->render(scene::prepare(far_sphere(33500.0 - 6000.0)), fp16);
    EXPECT_FALSE(beyond.gbuffer_fp16);
    EXPECT_NE(beyond.gbuffer_fallback, "");

    const render::Frame near = gpu().renderer->render(scene::prepare(test_support::small_scene()), fp16);
    EXPECT_TRUE(near.gbuffer_fp16);
    EXPECT_EQ(near.gbuffer_fallback, "");
    const render::Frame forward =
        gpu().renderer->render(scene::prepare(far_sphere(70000.0)), {render::Method::forward_phong});
    EXPECT_EQ(forward.gbuffer_fallback, "");  // no G-buffer, nothing to fall back from
}

}  // namespace
