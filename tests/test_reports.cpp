// timings.json (render::timings_report) from a frame whose numbers are all different, so that any
// field read from the wrong place shows.
#include <gtest/gtest.h>

#include "gpu/commands.h"
#include "render/renderer.h"
#include "render/reports.h"

namespace {

render::Frame frame_with_distinct_numbers() {
    render::Frame f;
    f.method = render::Method::deferred;
    f.width = 7, f.height = 5;
    f.frames = 3;
    f.gbuffer_fp16 = true;
    f.gbuffer_bytes_per_pixel = 32;
    f.passes = {{"gbuffer", 1.0, 0.5, 4.0}, {"culling", 2.0, 1.5, 5.0}, {"lighting", 3.0, 2.5, 6.0}};
    f.total = {"total", 6.5, 5.5, 14.0};
    f.stats.evaluated = 200;
    f.stats.in_range = 50;
    return f;
}

// Catches: passes_ms or total_ms taken from the slowest (or fastest) frame instead of the median.
TEST(TimingsReport, PassesAndTotalAreTheMedians) {
    const nlohmann::json j = render::timings_report(frame_with_distinct_numbers(), {"dev", "drv", 0, 0, true});
    EXPECT_EQ(j["passes_ms"]["gbuffer"], 1.0);
    EXPECT_EQ(j["passes_ms"]["culling"], 2.0);
    EXPECT_EQ(j["passes_ms"]["lighting"], 3.0);
    EXPECT_EQ(j["total_ms"], 6.5);
    ASSERT_EQ(j["passes"].size(), 3u);
    EXPECT_EQ(j["passes"][0]["min_ms"], 0.5);
    EXPECT_EQ(j["passes"][0]["max_ms"], 4.0);
    EXPECT_EQ(j["frames"], 3);
}

// Catches: a pass's median taken from the slowest or the first frame, or the middle of an even
// count taken as one of the two.
TEST(TimingsReport, FrameTimesSummariseToTheirMedian) {
    const render::PassTime odd = render::summarise("total", {5.0, 1.0, 3.0});
    EXPECT_EQ(odd.name, "total");
    EXPECT_EQ(odd.median_ms, 3.0);
    EXPECT_EQ(odd.min_ms, 1.0);
    EXPECT_EQ(odd.max_ms, 5.0);
    const render::PassTime even = render::summarise("lighting", {4.0, 1.0, 3.0, 2.0});
    EXPECT_EQ(even.median_ms, 2.5);
    EXPECT_EQ(render::summarise("one", {7.0}).median_ms, 7.0);
    EXPECT_EQ(render::summarise("none", {}).max_ms, 0.0);
}

// Catches: a pass's time measured from the frame's first timestamp instead of the one before it
// (the bench's passes and the viewer's overlay both take their times from these intervals).
TEST(TimingsReport, EachPassIsTheIntervalBetweenItsTimestamps) {
    EXPECT_EQ(gpu::intervals({0.0, 1.0, 3.0, 6.0}), (std::vector<double>{1.0, 2.0, 3.0}));
    EXPECT_EQ(gpu::intervals({2.5}), std::vector<double>{});
    EXPECT_EQ(gpu::intervals({}), std::vector<double>{});
}

// Catches: the culling efficiency upside down (in range / evaluated is at most 1), and the
// G-buffer precision labels swapped.
TEST(TimingsReport, EfficiencyAndPrecision) {
    const nlohmann::json j = render::timings_report(frame_with_distinct_numbers(), {"dev", "drv", 0, 0, true});
    EXPECT_DOUBLE_EQ(j["culling_efficiency"].get<double>(), 0.25);
    EXPECT_EQ(j["light_pixel_evaluations"], 200);
    EXPECT_EQ(j["light_pixel_pairs_in_range"], 50);
    EXPECT_EQ(j["gbuffer_precision"], "fp16");
    EXPECT_EQ(j["gbuffer_bytes_per_pixel"], 32);
    EXPECT_EQ(j["width"], 7);
    EXPECT_EQ(j["height"], 5);
}

// Catches: scene.json's matrices from the wrong aspect (height over width), unflipped y, or the
// wrong depth convention, against the matrices worked out by hand: a 90-degree field of view
// (f = 1 / tan 45 = 1), 200x100 (aspect 2), near 1, far 11, Vulkan's depth 0..1 and y down.
TEST(SceneReport, CameraMatricesWorkedOutByHand) {
    scene::Scene s;
    s.width = 200, s.height = 100;
    s.camera.position = {0.0, 0.0, 10.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.up = {0.0, 1.0, 0.0};
    s.camera.fov_y_deg = 90.0;
    s.camera.near_plane = 1.0;
    s.camera.far_plane = 11.0;
    const nlohmann::json camera = render::scene_report(s)["camera"];
    const double projection[4][4] = {{0.5, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, -1.1, -1.1}, {0, 0, -1, 0}};
    const double view[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -10}, {0, 0, 0, 1}};  // rows
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            EXPECT_NEAR(camera["projection_matrix"][r][c].get<double>(), projection[r][c], 1e-12) << r << "," << c;
            EXPECT_NEAR(camera["view_matrix"][r][c].get<double>(), view[r][c], 1e-12) << r << "," << c;
        }
    EXPECT_EQ(camera["size"], nlohmann::json({200, 100}));
}

}  // namespace
