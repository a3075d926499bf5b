// timings.json (render::timings_report) from a frame whose numbers are all different, so that any
// field read from the wrong place shows.
#include <gtest/gtest.h>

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

}  // namespace
