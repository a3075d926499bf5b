// timings.json (render::timings_report) from a frame whose numbers are all different, so that any
// field read from the wrong place shows.
#include <gtest/gtest.h>

#include "gpu/commands.h"
#include "render/renderer.h"
#include "render/reports.h"
#include "scene/prepared_scene.h"
#include "scene/scene_file.h"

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
    const nlohmann::json j = render::timings_report(frame_with_distinct_numbers(), {"dev", "drv", 0, 0, true}, 0.25);
    EXPECT_EQ(j["passes_ms"]["gbuffer"], 1.0);
    EXPECT_EQ(j["passes_ms"]["culling"], 2.0);
    EXPECT_EQ(j["passes_ms"]["lighting"], 3.0);
    EXPECT_EQ(j["total_ms"], 6.5);
    ASSERT_EQ(j["passes"].size(), 3u);
    EXPECT_EQ(j["passes"][0]["min_ms"], 0.5);
    EXPECT_EQ(j["passes"][0]["max_ms"], 4.0);
    EXPECT_EQ(j["frames"], 3);
    EXPECT_EQ(j["png_exposure"], 0.25);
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
    const nlohmann::json j = render::timings_report(frame_with_distinct_numbers(), {"dev", "drv", 0, 0, true}, 0.25);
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
    const nlohmann::json camera = render::scene_report(scene::prepare(s))["camera"];
    const double projection[4][4] = {{0.5, 0, 0, 0}, {0, -1, 0, 0}, {0, 0, -1.1, -1.1}, {0, 0, -1, 0}};
    const double view[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, -10}, {0, 0, 0, 1}};  // rows
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            EXPECT_NEAR(camera["projection_matrix"][r][c].get<double>(), projection[r][c], 1e-12) << r << "," << c;
            EXPECT_NEAR(camera["view_matrix"][r][c].get<double>(), view[r][c], 1e-12) << r << "," << c;
        }
    EXPECT_EQ(camera["size"], nlohmann::json({200, 100}));
}

// A scene of one listed light and 20000 generated ones, a cutoff giving them ranges and leaving
// some out: scene.json lists the one light and the generator by its parameters and seed, and
// read back and prepared it gives the same lights, bit for bit, in the same order.
// Catches: generated lights listed one by one (megabytes at a million lights), a generator
// recorded without its seed or a bound, the listed light lost or counted twice.
TEST(SceneReport, GeneratedLightsAsTheirGeneratorRemadeBitForBit) {
    scene::Scene s;
    s.point_lights.push_back({{1.0, 2.0, 3.0}, {0.5, 0.25, 0.125}, std::nullopt});
    s.light_generators.push_back({.count = 20000,
                                  .seed = 0xfedcba9876543210ull,
                                  .bounds_min = {-3.0, 0.1, -2.0},
                                  .bounds_max = {3.0, 2.0, 2.0},
                                  .color_min = {0.1, 0.2, 0.3},
                                  .color_max = {0.9, 0.8, 0.7},
                                  .intensity_min = 1e-12,
                                  .intensity_max = 2e-8});  // a few below the cutoff: out
    s.attenuation.cutoff = 0.01;
    s.tree_error = 0.125;
    s.tree_min_lights = 5;
    const scene::PreparedScene prepared = scene::prepare(s);
    ASSERT_GT(prepared.lights_below_cutoff(), 0);  // the removal is part of what must be remade
    const nlohmann::json report = render::scene_report(prepared);
    EXPECT_EQ(report["lights"].size(), 1u);
    ASSERT_EQ(report["light_generators"].size(), 1u);
    EXPECT_EQ(report["light_generators"][0]["seed"].get<std::uint64_t>(), 0xfedcba9876543210ull);
    EXPECT_LT(report.dump().size(), 8000u);

    const scene::PreparedScene again = scene::prepare(scene::parse_scene_json(report.dump(), "<scene.json>"));
    EXPECT_EQ(again.scene().tree_error, 0.125);  // deferred-tree's settings too: the same image
    EXPECT_EQ(again.scene().tree_min_lights, 5);
    const std::vector<scene::PointLight>& a = prepared.scene().point_lights;
    const std::vector<scene::PointLight>& b = again.scene().point_lights;
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].position, b[i].position) << i;
        EXPECT_EQ(a[i].color, b[i].color) << i;
        EXPECT_EQ(a[i].range, b[i].range) << i;
        EXPECT_EQ(a[i].generated, b[i].generated) << i;
    }
}

TEST(SceneReport, AreaLightsAndOrientedLightsAsGivenRemadeBitForBit) {
    scene::Scene s = scene::parse_scene_json(R"({"area_lights": [
        {"type": "quad", "center": [0.1, 3, -0.2], "u": [1.3, 0, 0.1], "v": [0, 0.05, 0.7], "power": 12, "samples": 300,
         "seed": 9},
        {"type": "disc", "center": [1, 2, 0], "normal": [0.3, -1, 0.2], "radius": 0.4, "intensity": 2, "samples": 50},
        {"type": "sphere", "center": [-1, 1, 0], "radius": 0.2, "color": [1, 0.5, 0.2], "samples": 77}],
        "lights": [{"type": "point", "position": [0, 1, 0], "normal": [0.2, 0.1, 1]}]})",
                                             "<scene>");
    const scene::PreparedScene prepared = scene::prepare(s);
    const nlohmann::json report = render::scene_report(prepared);
    EXPECT_EQ(report["lights"].size(), 1u) << "the samples are their area lights'";
    ASSERT_EQ(report["area_lights"].size(), 3u);
    EXPECT_LT(report.dump().size(), 8000u);
    const scene::PreparedScene again = scene::prepare(scene::parse_scene_json(report.dump(), "<scene.json>"));
    const std::vector<scene::PointLight>& a = prepared.scene().point_lights;
    const std::vector<scene::PointLight>& b = again.scene().point_lights;
    ASSERT_EQ(a.size(), 1u + 300u + 50u + 77u);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].position, b[i].position) << i;
        EXPECT_EQ(a[i].color, b[i].color) << i;
        EXPECT_EQ(a[i].normal, b[i].normal) << i;
        EXPECT_EQ(a[i].area_light, b[i].area_light) << i;
    }
}

}  // namespace
