// Tiled light culling: exact where it must be, within its stated bound where ranges cut lights.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/phong.h"
#include "render/reference_shading.h"
#include "scene/lights.h"
#include "shared.h"

namespace {

using test_support::compare_with_model;
using test_support::gpu;
using test_support::small_scene;

class Culling : public test_support::GpuTest {};

scene::LightGenerator lights_over_floor(int count, std::uint64_t seed = 5) {
    scene::LightGenerator g;
    g.count = count;
    g.seed = seed;
    g.bounds_min = {-4.0, 0.1, -4.0};
    g.bounds_max = {4.0, 2.5, 4.0};
    g.intensity_min = 0.1;
    g.intensity_max = 0.5;
    return g;
}

using test_support::render_with;

// Max |a - b| over RGB; a NaN or Inf anywhere makes it infinite (std::max would skip a NaN).
double max_difference(const render::Frame& a, const render::Frame& b, double& peak) {
    double diff = 0.0;
    peak = 0.0;
    for (size_t i = 0; i < a.color.size(); ++i) {
        if (i % 4 == 3) continue;
        if (!std::isfinite(a.color[i]) || !std::isfinite(b.color[i])) return INFINITY;
        peak = std::max(peak, double(b.color[i]));
        diff = std::max(diff, std::abs(double(a.color[i]) - double(b.color[i])));
    }
    return diff;
}

TEST_F(Culling, ZeroCutoffTiledEqualsNaive) {
    scene::Scene s = small_scene(80, 56);
    s.light_generators = {lights_over_floor(300)};
    s.attenuation.cutoff = 0.0;  // every range unlimited: every tile lists every light, in order
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame tiled = render_with(prepared, render::Method::deferred);
    const render::Frame naive = render_with(prepared, render::Method::deferred_naive);
    double peak = 0.0;
    const double diff = max_difference(tiled, naive, peak);
    std::printf("tiled vs naive: max difference %.3g of peak %.4g\n", diff, peak);
    EXPECT_LE(diff, 1e-6 * peak);
    EXPECT_EQ(tiled.stats.in_range, tiled.stats.evaluated);  // nothing to cull
    EXPECT_EQ(tiled.stats.overflow_tiles, 0);
}

TEST_F(Culling, TiledEqualsNaiveWithRangesOverThousandsOfLights) {
    // With ranges, both methods evaluate the same windowed model; the tiled lists are in ascending
    // light order, so a pixel sums the lights that reach it in the same order as the naive loop,
    // and the lights it skips contribute exactly 0 there. 3000 lights, of which each coarse list
    // holds fewer than its capacity: a light wrongly culled shows as any difference at all.
    // With a pool too small for every list, the tiles that find it full use their coarse lists,
    // which must give the same image.
    scene::Scene s = small_scene(192, 128);
    s.light_generators = {lights_over_floor(3000, 11)};
    s.attenuation.cutoff = 1.0;
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame naive = render_with(prepared, render::Method::deferred_naive);
    for (std::uint32_t pool : {0u, 600u}) {
        render::RenderOptions options{render::Method::deferred};
        options.pool_entries = pool;
        const render::Frame tiled = gpu().renderer->render(prepared, options);
        std::printf("pool %u: %d of %d tiles from coarse lists, %.1f lights per tile (at most %d)\n", pool,
                    tiled.stats.coarse_list_tiles, tiled.stats.covered_tiles, tiled.stats.mean_lights_per_tile,
                    tiled.stats.max_lights_per_tile);
        EXPECT_EQ(tiled.stats.coarse_overflow_tiles, 0);
        EXPECT_EQ(tiled.stats.overflow_tiles, 0);
        if (pool == 0)
            EXPECT_EQ(tiled.stats.coarse_list_tiles, 0);
        else
            EXPECT_GT(tiled.stats.coarse_list_tiles, tiled.stats.covered_tiles / 2);
        EXPECT_LT(tiled.stats.evaluated, naive.stats.evaluated / 4);  // it did cull
        EXPECT_EQ(tiled.stats.in_range, naive.stats.in_range);        // and kept every light in range
        size_t differing = 0;
        for (size_t i = 0; i < tiled.color.size(); ++i) differing += tiled.color[i] != naive.color[i] ? 1 : 0;
        EXPECT_EQ(differing, 0u);
        for (float v : tiled.color) ASSERT_TRUE(std::isfinite(v));
    }
}

TEST_F(Culling, TiledEqualsNaiveAtSizesThatAreNotMultiplesOfTheTiles) {
    // Partial tiles and partial coarse tiles at the right and bottom edges, and a single pixel.
    for (auto [width, height] : {std::pair(37, 23), std::pair(203, 9), std::pair(1, 1)}) {
        scene::Scene s = small_scene(width, height);
        if (width == 1) s.camera.target = {0.0, 1.0, 0.0};  // the single pixel sees the sphere
        s.light_generators = {lights_over_floor(500, 3)};
        s.attenuation.cutoff = 0.5;
        const scene::PreparedScene prepared = scene::prepare(s);
        const render::Frame tiled = render_with(prepared, render::Method::deferred);
        const render::Frame naive = render_with(prepared, render::Method::deferred_naive);
        EXPECT_EQ(tiled.stats.in_range, naive.stats.in_range) << width << "x" << height;
        EXPECT_LT(tiled.stats.evaluated, naive.stats.evaluated) << width << "x" << height;  // it did cull
        EXPECT_GT(tiled.stats.covered_pixels, 0u) << width << "x" << height;
        size_t differing = 0;
        for (size_t i = 0; i < tiled.color.size(); ++i) {
            ASSERT_TRUE(std::isfinite(tiled.color[i]));
            differing += tiled.color[i] != naive.color[i] ? 1 : 0;
        }
        EXPECT_EQ(differing, 0u) << width << "x" << height;
    }
}

// The cutoff's promise (docs/model.md), checked from first principles. For inverse-square
// attenuation a light of peak colour L reaches R = sqrt(L / eps) (where L / R^2 = eps), and inside
// it the window w = (1 - (r/R)^4)^2 scales its contribution. So, with the ranges computed here and
// not taken from the renderer:
// - the tiled image is the windowed model: equal to it up to the lighting pass's float error,
//   1e-4 of the pixel's own value plus 1e-6 (test_deferred_vs_model.cpp: 1.6e-5 at m = 64; near a
//   light, float positions (ulp 2.4e-7 at 3 units) change 1/r^2 by 5e-5 of itself at r = 0.01).
//   A light dropped from a tile's list, or cut off short of R, takes away a share of the pixel's
//   light of the order of 1 / (the lights that reach it): at least 1e-3 here.
// - against the exact model (no ranges) each light i changes a pixel by at most
//   b_i = max(L_i) att_i(r) (1 - w_i(r)) times the reflectance factor (beta max rho + gamma max rho_s),
//   which is <= 1.09 eps inside the range and <= eps beyond it, so per pixel the error is at most
//   the sum of the b_i (plus float rounding).
void expect_within_cutoff_bound(int light_count, double cutoff, int width = 64, int height = 44) {
    scene::Scene s = small_scene(width, height);
    s.point_lights.clear();
    s.light_generators = {lights_over_floor(light_count)};
    s.attenuation.cutoff = cutoff;
    ASSERT_EQ(s.attenuation.model, scene::AttenuationModel::inverse_square);
    const render::Frame tiled = render_with(scene::prepare(s), render::Method::deferred);

    scene::Scene exact = s;
    exact.attenuation.cutoff = 0.0;
    scene::expand_light_generators(exact);
    scene::Scene windowed = exact;  // the same lights, each given its range by hand
    for (scene::PointLight& light : windowed.point_lights)
        light.range = std::sqrt(std::max({light.color.r, light.color.g, light.color.b}) / cutoff);
    const std::vector<glm::dvec4> reference = render::shade_reference(tiled.gbuffer, exact);
    const std::vector<glm::dvec4> windowed_reference = render::shade_reference(tiled.gbuffer, windowed);
    ASSERT_EQ(tiled.light_count, light_count) << "pick a cutoff that removes no light";

    double max_rho = 0.0, max_rho_s = 0.0;
    for (const auto& o : s.objects) {
        max_rho = std::max({max_rho, o.material.albedo.r, o.material.albedo.g, o.material.albedo.b});
        max_rho_s = std::max({max_rho_s, o.material.specular.r, o.material.specular.g, o.material.specular.b});
    }
    const double factor = s.shading.beta * max_rho + s.shading.gamma * max_rho_s;
    double worst_windowed = 0.0, worst_error = 0.0, worst_light_bound = 0.0, worst_sum = 0.0;
    for (size_t i = 0; i < reference.size(); ++i) {
        if (reference[i].a == 0.0) continue;
        const glm::dvec3 p = tiled.gbuffer.world_position(i);
        double bound = 0.0;
        for (const scene::PointLight& light : windowed.point_lights) {
            const double r = glm::length(light.position - p);
            const double peak_color = std::max({light.color.r, light.color.g, light.color.b});
            const double b =
                peak_color * model::attenuation(s.attenuation, r) * (1.0 - model::range_window(r, light.range));
            worst_light_bound = std::max(worst_light_bound, b / cutoff);
            bound += b;
        }
        bound *= factor;
        worst_sum = std::max(worst_sum, bound / (factor * cutoff));
        for (int c = 0; c < 3; ++c) {
            const double gpu = tiled.color[4 * i + c];
            const double float_tolerance = 1e-4 * std::abs(windowed_reference[i][c]) + 1e-6;
            const double windowed_error = std::abs(gpu - windowed_reference[i][c]);
            ASSERT_LE(windowed_error, float_tolerance) << "pixel " << i << ": not the windowed model";
            const double error = std::abs(gpu - reference[i][c]);
            ASSERT_LE(error, bound + float_tolerance) << "pixel " << i << ": beyond the cutoff's bound";
            worst_windowed = std::max(worst_windowed, windowed_error / float_tolerance);
            worst_error = std::max(worst_error, error);
        }
    }
    std::printf(
        "%d lights, cutoff %g: against the windowed model %.2f of the tolerance; against the exact "
        "one %.3g, the largest bound %.1f x (factor x cutoff); culling efficiency %.2f, %.1f lights "
        "per covered tile\n",
        light_count, cutoff, worst_windowed, worst_error, worst_sum,
        double(tiled.stats.in_range) / double(std::max<std::uint64_t>(tiled.stats.evaluated, 1)),
        tiled.stats.mean_lights_per_tile);
    // The window's own promise, over every light and pixel seen: b_i <= 1.09 eps.
    EXPECT_LE(worst_light_bound, 1.09);
    EXPECT_LT(tiled.stats.evaluated, uint64_t(light_count) * tiled.stats.covered_pixels);  // it did cull
}

TEST_F(Culling, OneLightWithinBound) { expect_within_cutoff_bound(1, 0.01); }
TEST_F(Culling, HundredLightsWithinBound) { expect_within_cutoff_bound(100, 0.01); }
TEST_F(Culling, TenThousandLightsWithinBound) { expect_within_cutoff_bound(10000, 2.0, 128, 96); }

TEST_F(Culling, TileWithMoreLightsThanItsListIsExact) {
    // Thousands of lights piled over one spot: their coarse lists overflow (the tiles below test
    // every light), and with a pool too small for their lists those tiles are shaded with every light.
    scene::Scene s = small_scene(48, 32);
    scene::LightGenerator pile = lights_over_floor(3 * TILE_LIGHT_CAPACITY);
    pile.bounds_min = {0.5, 0.05, 0.5};
    pile.bounds_max = {0.7, 0.15, 0.7};
    pile.intensity_min = pile.intensity_max = 0.002;
    s.light_generators = {pile};
    s.attenuation.cutoff = 1e-5;  // ranges of about 14: every tile near the pile is reached by all
    const scene::PreparedScene prepared = scene::prepare(s);
    for (std::uint32_t pool : {200000u, 4000u}) {
        render::RenderOptions options{render::Method::deferred};
        options.pool_entries = pool;
        const render::Frame tiled = gpu().renderer->render(prepared, options);
        EXPECT_GT(tiled.stats.coarse_overflow_tiles, 0);
        if (pool == 200000u) {
            EXPECT_EQ(tiled.stats.overflow_tiles, 0);  // every list fitted
            EXPECT_GT(tiled.stats.max_lights_per_tile, TILE_LIGHT_CAPACITY);
        } else {
            EXPECT_GT(tiled.stats.overflow_tiles, 0);
            EXPECT_LE(tiled.stats.pool_used, pool);
        }
        const test_support::Comparison c = compare_with_model(tiled, prepared);
        EXPECT_EQ(c.non_finite, 0);
        EXPECT_LE(c.max_relative_error, 1e-4);
    }
}

TEST_F(Culling, CameraInsideALightAndALightBehindTheCamera) {
    scene::Scene s = small_scene();
    s.attenuation.cutoff = 0.05;
    s.point_lights = {{s.camera.position + glm::dvec3(0.1, 0.0, 0.0), {3.0, 3.0, 3.0}, std::nullopt},   // around the camera
                      {s.camera.position + glm::dvec3(0.0, 0.5, 2.0), {2.0, 1.0, 0.5}, std::nullopt}};  // behind it
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame tiled = render_with(prepared, render::Method::deferred);
    const test_support::Comparison c = compare_with_model(tiled, prepared);
    EXPECT_EQ(c.non_finite, 0);
    EXPECT_GT(c.peak, 0.0);
    EXPECT_LE(c.max_relative_error, 1e-4);
}

TEST_F(Culling, LightExactlyOnASurfacePoint) {
    // r = 0 exactly: the light is placed at a position read back from the G-buffer, so one pixel
    // shades a light at zero distance (inverse-square, capped at MIN_LIGHT_DISTANCE: finite).
    scene::Scene s = small_scene(32, 24);
    const render::Frame first = render_with(scene::prepare(s), render::Method::deferred);
    const size_t centre = size_t(12) * 32 + 16;
    ASSERT_EQ(first.gbuffer.position[centre].w, 1.0f);
    const glm::dvec3 on_surface = first.gbuffer.world_position(centre);  // exact: origin + a float, in double
    s.point_lights = {{on_surface, {1e-3, 1e-3, 1e-3}, std::nullopt}};
    const scene::PreparedScene prepared = scene::prepare(s);
    for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
        const render::Frame frame = render_with(prepared, method);
        const test_support::Comparison c = compare_with_model(frame, prepared);
        EXPECT_EQ(c.non_finite, 0);
        // The pixel at r = 0 is the peak: 1e-3 * 1e8 * (beta rho + gamma rho_s) on the sphere or floor.
        EXPECT_GT(c.peak, 1e4);
        EXPECT_LE(c.max_relative_error, 1e-4);
    }
}

TEST_F(Culling, CutoffRangesFollowTheAttenuation) {
    scene::Attenuation att;
    att.model = scene::AttenuationModel::inverse_square;
    EXPECT_DOUBLE_EQ(*scene::cutoff_range(att, 4.0, 0.01), 20.0);  // 4 / r^2 = 0.01
    att = {scene::AttenuationModel::polynomial, 1.0, 0.0, 1.0, 0.0};
    EXPECT_DOUBLE_EQ(*scene::cutoff_range(att, 5.0, 1.0), 2.0);  // 5 / (1 + r^2) = 1
    att.kq = 0.0;
    att.kl = 2.0;
    EXPECT_DOUBLE_EQ(*scene::cutoff_range(att, 5.0, 1.0), 2.0);  // 5 / (1 + 2 r) = 1
    att.kl = 0.0;
    EXPECT_FALSE(scene::cutoff_range(att, 5.0, 1.0).has_value());  // constant above epsilon: unlimited
    EXPECT_EQ(*scene::cutoff_range(att, 0.5, 1.0), 0.0);           // never above epsilon
    // kl != 0 and kq != 1, where a lost parenthesis or sign in the quadratic formula shows (with
    // kl = 0, kq = 1 above, (-kl + sqrt(...)) / 2 * kq gives the same root):
    att = {scene::AttenuationModel::polynomial, 1.0, 2.0, 3.0, 0.0};
    EXPECT_NEAR(*scene::cutoff_range(att, 17.0, 1.0), 2.0, 1e-12);  // 17 / (1 + 2*2 + 3*4) = 1
    att = {scene::AttenuationModel::polynomial, 0.5, 1.0, 0.25, 0.0};
    EXPECT_NEAR(*scene::cutoff_range(att, 4.25, 0.5), 4.0, 1e-12);  // 4.25 / (0.5 + 4 + 4) = 0.5
    att.model = scene::AttenuationModel::none;
    EXPECT_FALSE(scene::cutoff_range(att, 5.0, 1.0).has_value());
    att.model = scene::AttenuationModel::inverse_square;
    EXPECT_FALSE(scene::cutoff_range(att, 5.0, 0.0).has_value());  // epsilon 0: exact
}

// Catches: generated lights that drop their intensity (the GPU and the model would share the
// wrong lights). Every light lies in the box, with colour x intensity in the products of the ranges.
TEST_F(Culling, GeneratedLightsHaveTheirBoxColourAndIntensity) {
    scene::LightGenerator g = lights_over_floor(500, 9);
    g.color_min = {0.2, 0.4, 0.6};
    g.color_max = {0.3, 0.5, 0.9};
    const std::vector<scene::PointLight> lights = scene::generate_lights(g);
    ASSERT_EQ(lights.size(), 500u);
    double brightest = 0.0;
    for (const scene::PointLight& l : lights) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_GE(l.position[c], g.bounds_min[c]);
            EXPECT_LE(l.position[c], g.bounds_max[c]);
            EXPECT_GE(l.color[c], g.color_min[c] * g.intensity_min);
            EXPECT_LE(l.color[c], g.color_max[c] * g.intensity_max);
        }
        EXPECT_FALSE(l.range.has_value());
        brightest = std::max(brightest, l.color.b);
    }
    EXPECT_GT(brightest, 0.8 * g.color_max.b * g.intensity_max);  // the whole range is used
}

TEST_F(Culling, LightsNeverAboveTheCutoffAreRemovedAndCounted) {
    scene::Scene s = small_scene();
    s.attenuation = {scene::AttenuationModel::polynomial, 1.0, 0.0, 1.0, 0.5};
    s.point_lights = {{{0.0, 2.0, 0.0}, {0.4, 0.4, 0.4}, std::nullopt},   // 0.4 / 1 < 0.5 everywhere
                      {{1.0, 2.0, 0.0}, {2.0, 2.0, 2.0}, std::nullopt}};  // reaches sqrt(3)
    const render::Frame frame = render_with(scene::prepare(s), render::Method::deferred);
    EXPECT_EQ(frame.lights_below_cutoff, 1);
    EXPECT_EQ(frame.light_count, 1);
}

}  // namespace
