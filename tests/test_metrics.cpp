// The benchmark's image metrics (src/bench/metrics.cpp) on images small enough to compute by hand.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "bench/metrics.h"
#include "bench/scale_study.h"
#include "io/image_files.h"

namespace {

// Two pixels. The truth's peak, 2, is in a blue channel: a peak over red and green only would be 1.
const std::vector<glm::dvec4> truth = {{1.0, 1.0, 1.0, 1.0}, {0.5, 0.0, 2.0, 1.0}};
// The frame: +0.2 on the first red, -0.4 on the last blue, every other channel exact.
const std::vector<float> frame_rgba = {1.2f, 1.0f, 1.0f, 1.0f, 0.5f, 0.0f, 1.6f, 1.0f};

// Catches: RMSE without its square root, max error or RMSE not made relative to the peak, the
// peak taken over fewer channels (each changes the numbers below by far more than float rounding).
TEST(Metrics, RmseAndMaxErrorByHand) {
    const bench::ImageError e = bench::compare_images(frame_rgba, truth, 1.0);
    EXPECT_DOUBLE_EQ(e.peak, 2.0);
    // RMSE = sqrt((0.2^2 + 0.4^2) / 6 channels) / peak = sqrt(0.2 / 6) / 2 = 0.0912871;
    // float(1.2) and float(1.6) are off by < 6e-8, which moves it by < 1e-7.
    EXPECT_NEAR(e.rmse, std::sqrt(0.2 / 6.0) / 2.0, 1e-6);
    EXPECT_NEAR(e.max_abs, 0.4 / 2.0, 1e-6);
    EXPECT_EQ(e.non_finite, 0);
}

// Catches: 20 log10 of a mean square (PSNR is 10 log10(1 / MSE)), and the frame tone-mapped
// without the exposure the truth gets. With exposure 0.5 the two differing channels map to
// srgb(0.6) - srgb(0.5) and srgb(0.8) - srgb(1.0) (the lecture's piecewise sRGB, checked against
// its formula in test_image_files.cpp).
TEST(Metrics, PsnrOfTheToneMappedImagesByHand) {
    const double exposure = 0.5;
    const bench::ImageError e = bench::compare_images(frame_rgba, truth, exposure);
    const double d1 = io::srgb_encode(double(1.2f) * exposure) - io::srgb_encode(1.0 * exposure);
    const double d2 = io::srgb_encode(double(1.6f) * exposure) - io::srgb_encode(2.0 * exposure);
    const double mse = (d1 * d1 + d2 * d2) / 6.0;
    EXPECT_NEAR(e.psnr_db, 10.0 * std::log10(1.0 / mse), 1e-9);
    EXPECT_NEAR(e.psnr_db, 26.755, 0.001);  // the same number, worked out once by hand: d1 = 0.0624, d2 = -0.0937
    // Identical images: no error, infinite PSNR.
    const std::vector<float> same = {1.0f, 1.0f, 1.0f, 1.0f, 0.5f, 0.0f, 2.0f, 1.0f};
    const bench::ImageError zero = bench::compare_images(same, truth, exposure);
    EXPECT_EQ(zero.rmse, 0.0);
    EXPECT_EQ(zero.max_abs, 0.0);
    EXPECT_TRUE(std::isinf(zero.psnr_db));
}

// Catches: a NaN counted into (and so poisoning) the error sums instead of being counted apart.
TEST(Metrics, NonFiniteChannelsAreCountedApart) {
    std::vector<float> bad = frame_rgba;
    bad[1] = NAN;
    bad[5] = INFINITY;
    const bench::ImageError e = bench::compare_images(bad, truth, 1.0);
    EXPECT_EQ(e.non_finite, 2);
    EXPECT_NEAR(e.rmse, std::sqrt(0.2 / 4.0) / 2.0, 1e-6);  // four finite channels remain
    EXPECT_TRUE(std::isinf(e.psnr_db));                     // both differing channels exceed 1: tone-mapped they agree
}

// A 16x4 image of two 8x8 tiles side by side (cut to 4 rows): the truth a ramp in x, which steps
// at the border by its own; the frame adds an offset to the right tile. Only the offset counts,
// and only where both pixels are covered.
// Catches: the truth's own step counted as a seam, a border missed, uncovered pixels counted.
TEST(Metrics, TileSeamsCountOnlyTheStepBeyondTheTruths) {
    const int width = 16, height = 4;
    std::vector<glm::dvec4> ramp(width * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) ramp[y * width + x] = glm::dvec4(0.1 + 0.02 * x, 0.2, 0.3, 1.0);
    ramp[0 * width + 8].a = 0;  // an uncovered pixel at the border: its pair is not counted
    std::vector<float> frame(4 * ramp.size());
    for (size_t i = 0; i < ramp.size(); ++i)
        for (int c = 0; c < 4; ++c) frame[4 * i + c] = float(ramp[i][c]);
    const bench::TileSeams none = bench::tile_seams(frame, ramp, width, height, 8, 1.0);
    EXPECT_EQ(none.pairs, 3);
    EXPECT_EQ(none.above, 0);
    EXPECT_LT(none.max_excess_255, 0.01);  // float's rounding of the frame only
    for (int y = 0; y < height; ++y)
        for (int x = 8; x < width; ++x) frame[4 * (y * width + x)] += 0.01f;
    const bench::TileSeams seams = bench::tile_seams(frame, ramp, width, height, 8, 1.0);
    const double expected = 255.0 * (io::srgb_encode(double(float(0.26)) + 0.01) - io::srgb_encode(0.26));
    EXPECT_EQ(seams.above, 3);
    EXPECT_NEAR(seams.max_excess_255, expected, 0.02);
    EXPECT_GT(expected, 2.0);
}

// Three pixels over two frames: one stable and steady, one stable whose frame jumps by 0.02, one
// whose truth itself changes (an edge passing), which is not counted.
// Catches: a changing truth counted as flicker, the frame's jump missed.
TEST(Metrics, FlickerCountsJumpsWhereTheTruthIsStable) {
    const std::vector<glm::dvec4> before = {{0.3, 0.3, 0.3, 1}, {0.3, 0.3, 0.3, 1}, {0.3, 0.3, 0.3, 1}};
    const std::vector<glm::dvec4> after = {{0.3, 0.3, 0.3, 1}, {0.3, 0.3, 0.3, 1}, {0.6, 0.3, 0.3, 1}};
    const std::vector<float> previous = {0.3f, 0.3f, 0.3f, 1, 0.3f, 0.3f, 0.3f, 1, 0.3f, 0.3f, 0.3f, 1};
    const std::vector<float> frame = {0.3f, 0.3f, 0.3f, 1, 0.32f, 0.3f, 0.3f, 1, 0.9f, 0.3f, 0.3f, 1};
    const bench::Flicker f = bench::flicker(previous, before, frame, after, 1.0);
    EXPECT_EQ(f.stable, 2);
    EXPECT_EQ(f.flickering, 1);
    EXPECT_NEAR(f.max_excess_255, 255.0 * (io::srgb_encode(double(0.32f)) - io::srgb_encode(double(0.3f))), 1e-9);
}

// The scale study's slope (bench/scale_study.h): a power law's exponent exactly; the pairs that
// cannot be on log axes left out; no slope from fewer than two points or one x.
TEST(Metrics, LogLogSlopeOfAPowerLaw) {
    const std::vector<double> x = {1e3, 4e3, 1.6e4, 6.5e4, 1e6};
    std::vector<double> y, flat(x.size(), 7.0);
    for (double v : x) y.push_back(3.0 * std::pow(v, 0.25));
    EXPECT_NEAR(bench::log_log_slope(x, y), 0.25, 1e-12);
    EXPECT_NEAR(bench::log_log_slope(x, flat), 0.0, 1e-12);
    EXPECT_NEAR(bench::log_log_slope({1, 2, 0, -1, 4}, {1, 4, 5, 6, 16}), 2.0, 1e-12);  // x <= 0 left out
    EXPECT_NEAR(bench::log_log_slope({1, 2, 4}, {2, 0, 8}), 1.0, 1e-12);                // y <= 0 left out
    EXPECT_TRUE(std::isnan(bench::log_log_slope({5}, {1})));
    EXPECT_TRUE(std::isnan(bench::log_log_slope({3, 3, 3}, {1, 2, 3})));
    EXPECT_TRUE(std::isnan(bench::log_log_slope({1, 2}, {1, std::nan("")})));
}

}  // namespace
