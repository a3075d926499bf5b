// view --benchmark's numbers: the camera's turn, the quantiles, the warm-up left out, the file's
// fields and the presentation's share, worked out by hand for small runs.
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "scene/camera.h"
#include "viewer/benchmark.h"
#include "viewer/camera_controller.h"

namespace {

using viewer::BenchmarkRun;

TEST(ViewerBenchmark, QuantilesAreNearestRank) {
    EXPECT_EQ(viewer::quantile({}, 0.5), 0.0);
    EXPECT_EQ(viewer::quantile({7}, 0.99), 7.0);
    // Ten values, unsorted: the median is the 6th smallest (rank 5 of 0..9), p95 and p99 the largest.
    const std::vector<double> v{10, 1, 9, 2, 8, 3, 7, 4, 6, 5};
    EXPECT_EQ(viewer::quantile(v, 0.5), 6.0);
    EXPECT_EQ(viewer::quantile(v, 0.95), 10.0);
    EXPECT_EQ(viewer::quantile(v, 0.0), 1.0);
}

TEST(ViewerBenchmark, TheCameraMakesOneTurnOverTheRun) {
    scene::Camera camera;
    camera.position = {0, 1, 5};
    camera.target = {0, 1, 0};
    const auto at = [&](double fraction) {
        viewer::CameraController c(camera);
        c.orbit(viewer::benchmark_orbit_pixels(fraction, 720), 0, 720);
        return c.apply(camera).position;
    };
    // The start and the end of the run are the scene's camera; half way it is opposite the target.
    EXPECT_NEAR(glm::distance(at(0.0), camera.position), 0.0, 1e-9);
    EXPECT_NEAR(glm::distance(at(1.0), camera.position), 0.0, 1e-9);
    EXPECT_NEAR(glm::distance(at(0.5), glm::dvec3(0, 1, -5)), 0.0, 1e-9);
    // A quarter: 90 degrees about +y, at the same distance and height.
    const glm::dvec3 quarter = at(0.25);
    EXPECT_NEAR(glm::distance(quarter, camera.target), 5.0, 1e-9);
    EXPECT_NEAR(quarter.y, 1.0, 1e-9);
    EXPECT_NEAR(std::abs(quarter.x), 5.0, 1e-9);
    // Beyond the run's end the camera stays where it ended.
    EXPECT_EQ(viewer::benchmark_orbit_pixels(1.5, 720), viewer::benchmark_orbit_pixels(1.0, 720));
}

BenchmarkRun small_run() {
    BenchmarkRun r;
    r.seconds = 2;
    r.wall_s = 0.5;
    r.method = "deferred";
    // Two warm-up frames (slow: pipelines compiled), then five.
    r.gpu_frame_ms = {900, 500, 10, 20, 30, 40, 100};
    r.cpu_frame_ms = {950, 520, 12, 22, 32, 42, 102};
    r.pass_ms["lighting"] = {800, 400, 8, 16, 24, 32, 90};
    r.pass_ms["present"] = {100, 100, 1, 2, 3, 4, 5};
    return r;
}

TEST(ViewerBenchmark, TheWarmUpIsLeftOutOfEveryNumber) {
    const nlohmann::json j = viewer::benchmark_json(small_run());
    EXPECT_EQ(j["benchmark"]["frames"], 5);
    EXPECT_EQ(j["benchmark"]["warmup_frames"], 2);
    EXPECT_EQ(j["gpu_frame_ms_each"], nlohmann::json({10, 20, 30, 40, 100}));
    EXPECT_EQ(j["gpu_frame_ms"]["median"], 30.0);
    EXPECT_EQ(j["gpu_frame_ms"]["p95"], 100.0);
    EXPECT_EQ(j["gpu_frame_ms"]["max"], 100.0);
    EXPECT_EQ(j["gpu_frame_ms"]["min"], 10.0);
    EXPECT_DOUBLE_EQ(j["gpu_frame_ms"]["mean"].get<double>(), 40.0);
    EXPECT_EQ(j["cpu_frame_ms"]["median"], 32.0);
    EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 10.0);  // 5 frames in 0.5 s
    ASSERT_EQ(j["passes"].size(), 2u);
    EXPECT_EQ(j["passes"][0]["name"], "lighting");
    EXPECT_EQ(j["passes"][0]["median"], 24.0);
    EXPECT_EQ(j["passes"][1]["name"], "present");
    // The presentation's median (3 ms) against the frame's (30 ms).
    EXPECT_DOUBLE_EQ(j["present_share"].get<double>(), 0.1);
    const std::string line = viewer::benchmark_line(j);
    EXPECT_NE(line.find("5 frames measured"), std::string::npos) << line;
    EXPECT_NE(line.find("10.00 fps"), std::string::npos) << line;
    EXPECT_NE(line.find("presentation 10.0% of the frame"), std::string::npos) << line;
}

TEST(ViewerBenchmark, NoFrameAfterTheWarmUpIsAnError) {
    BenchmarkRun r = small_run();
    r.gpu_frame_ms.resize(2);
    EXPECT_THROW(viewer::benchmark_json(r), std::runtime_error);
}

}  // namespace
