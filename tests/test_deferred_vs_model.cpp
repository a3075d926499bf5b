// The deferred path (G-buffer + compute lighting) against the CPU double model, per pixel, on the
// same G-buffer: this isolates the float precision of the lighting pass.
//
// Tolerance, relative to the image peak: 2^-16 + sqrt(m_max) * 2^-20 (test_support::lighting_tolerance;
// docs/model.md derives it). The GPU evaluates s^m from 1 - s computed without cancellation, so
// the float rounding of the directions (estimated at 26 ulps of angle, 1.5e-6) costs at most
// 0.61 sqrt(m) times that in the highlight; the 2^-16 floor covers the sums over lights and the attenuation.
// Measured on lavapipe: 6.6e-7 at m = 64 (tolerance 2.3e-5) and 4.8e-6 at m = 2000 (5.8e-5);
// tests/test_highlight_precision.cpp zooms in on highlights up to m = 10000.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <glm/gtc/packing.hpp>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "render/reference_shading.h"

namespace {

class DeferredVsModel : public test_support::GpuTest {};

using test_support::compare_with_model;
using test_support::gpu;
using test_support::small_scene;

// Both GPU lighting methods, tiled and all-lights, against the model; `options` sets the rest.
void expect_matches_model(const scene::Scene& scene, render::RenderOptions options = {}) {
    const scene::PreparedScene prepared = scene::prepare(scene);
    for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
        SCOPED_TRACE(render::method_name(method));
        options.method = method;
        const render::Frame frame = gpu().renderer->render(prepared, options);
        const test_support::Comparison c = compare_with_model(frame, prepared);
        std::printf("%s: max abs error %.3g, peak %.4g, relative %.3g, covered %d px\n",
                    render::method_name(method).c_str(), c.max_abs_error, c.peak, c.max_relative_error, c.covered_pixels);
        EXPECT_EQ(c.non_finite, 0);
        EXPECT_EQ(c.coverage_mismatches, 0);
        EXPECT_GT(c.covered_pixels, 0);
        EXPECT_GT(c.peak, 0.0);
        EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(scene));
    }
}

scene::LightGenerator generator(int count) {
    scene::LightGenerator g;
    g.count = count;
    g.seed = 42;
    g.bounds_min = {-4.0, 0.2, -4.0};
    g.bounds_max = {4.0, 3.0, 4.0};
    g.intensity_min = 0.2;
    g.intensity_max = 1.0;
    return g;
}

TEST_F(DeferredVsModel, InverseSquarePhong) { expect_matches_model(small_scene()); }

TEST_F(DeferredVsModel, NoAttenuationBlinnPhong) {
    scene::Scene s = small_scene();
    s.attenuation.model = scene::AttenuationModel::none;
    s.shading.specular = scene::SpecularModel::blinn_phong;
    s.point_lights[0].color = {0.3, 0.3, 0.3};
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, PolynomialAttenuation) {
    scene::Scene s = small_scene();
    s.attenuation = {scene::AttenuationModel::polynomial, 1.0, 0.35, 0.44};
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, FogOnAndBackgroundIsFogColour) {
    scene::Scene s = small_scene();
    s.fog = {true, 4.0, 9.0, {0.3, 0.35, 0.4}};
    expect_matches_model(s);
    s.fog.end = s.fog.start;  // the hard step
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, DirectionalAndPointLights) {
    scene::Scene s = small_scene();
    s.directional_lights.push_back({glm::normalize(glm::dvec3(-0.3, -1.0, -0.5)), {0.8, 0.7, 0.6}});
    s.directional_lights.push_back({{0.0, 1.0, 0.0}, {5.0, 5.0, 5.0}});  // from below: lights nothing seen
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, UnspecialisedAndHalfPrecisionGBuffer) {
    // The run-time branches of every feature (no specialisation), with fog, both light types and
    // polynomial attenuation; then the fp16 variants of the culling and lighting shaders (the model
    // reads the same fp16 G-buffer, so the bound is unchanged).
    scene::Scene s = small_scene();
    s.fog = {true, 4.0, 9.0, {0.3, 0.35, 0.4}};
    s.attenuation = {scene::AttenuationModel::polynomial, 1.0, 0.35, 0.44};
    s.directional_lights.push_back({glm::normalize(glm::dvec3(-0.3, -1.0, -0.5)), {0.8, 0.7, 0.6}});
    render::RenderOptions unspecialised;
    unspecialised.specialise = false;
    expect_matches_model(s, unspecialised);
    s.shading.specular = scene::SpecularModel::blinn_phong;
    expect_matches_model(s, unspecialised);
    render::RenderOptions half;
    half.gbuffer_fp16 = true;
    expect_matches_model(s, half);
}

TEST_F(DeferredVsModel, SixteenLights) {
    scene::Scene s = small_scene();
    s.light_generators = {generator(16)};
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, ThousandLightsBothSpecularForms) {
    scene::Scene s = small_scene(64, 48);
    s.light_generators = {generator(1000)};
    expect_matches_model(s);
    s.shading.specular = scene::SpecularModel::blinn_phong;
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, ShininessZeroAndVeryHigh) {
    scene::Scene s = small_scene();
    s.objects[1].material.shininess = 0.0;
    expect_matches_model(s);
    s.objects[1].material.shininess = 2000.0;
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, LightsWithRange) {
    scene::Scene s = small_scene();
    s.light_generators = {generator(64)};
    for (auto& l : s.point_lights) l.range = 2.0;
    s.point_lights.push_back({{-1.0, 1.5, 1.0}, {2.0, 1.0, 0.5}, 1.5});
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, LightTouchingTheFloorStaysFinite) {
    // r -> 0: the light sits 1e-6 above the floor. The GPU works camera-relative, where the camera
    // is 3 units away, so float cannot place the light to better than 2.4e-7 (an ulp at 3): near
    // the light 1/r^2 turns that into a large relative difference, and on the floor n.l = h / r
    // carries the 24% error of the height h itself. So: finite everywhere, and within the issue's
    // 1e-4 of the model wherever the light is more than 0.05 away (measured 5.1e-5).
    scene::Scene s = small_scene();
    const glm::dvec3 light(0.7, 1e-6, 1.6);
    s.point_lights = {{light, {1.0, 1.0, 1.0}, std::nullopt}};
    const scene::PreparedScene prepared = scene::prepare(s);
    for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
        const render::Frame frame = gpu().renderer->render(prepared, {method});
        const std::vector<glm::dvec4> reference = render::shade_reference(frame.gbuffer, prepared.scene());
        double peak = 0, err = 0;
        int non_finite = 0, near_light = 0;
        for (size_t i = 0; i < reference.size(); ++i) {
            for (int c = 0; c < 4; ++c) non_finite += std::isfinite(frame.color[4 * i + c]) ? 0 : 1;
            if (reference[i].a == 0.0) continue;
            if (glm::length(frame.gbuffer.world_position(i) - light) < 0.05) {
                ++near_light;
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                peak = std::max(peak, reference[i][c]);
                err = std::max(err, std::abs(frame.color[4 * i + c] - reference[i][c]));
            }
        }
        EXPECT_EQ(non_finite, 0);
        EXPECT_GT(near_light, 0);
        EXPECT_LE(err / peak, 1e-4);
    }
}

TEST_F(DeferredVsModel, SceneWithoutLightsIsAmbientOnly) {
    scene::Scene s = small_scene(17, 9);
    s.point_lights.clear();  // an empty light buffer: nothing to copy (the sanitizer build checks it)
    s.directional_lights.clear();
    s.light_generators.clear();
    expect_matches_model(s);
}

TEST_F(DeferredVsModel, EmptySceneIsAllBackground) {
    scene::Scene s = small_scene(17, 9);
    s.objects.clear();
    s.background = {0.25, 0.5, 0.75};
    auto& g = gpu();
    const render::Frame frame = g.renderer->render(scene::prepare(s), {render::Method::deferred});
    for (size_t i = 0; i < frame.color.size(); i += 4) {
        ASSERT_EQ(frame.color[i], 0.25f);
        ASSERT_EQ(frame.color[i + 1], 0.5f);
        ASSERT_EQ(frame.color[i + 2], 0.75f);
        ASSERT_EQ(frame.color[i + 3], 0.0f);
    }
}

TEST_F(DeferredVsModel, OddSizesAndOnePixel) {
    expect_matches_model(small_scene(37, 23));
    scene::Scene one = small_scene(1, 1);
    one.camera.target = {0.0, 1.0, 0.0};  // the single pixel sees the sphere
    expect_matches_model(one);
}

TEST_F(DeferredVsModel, ReferenceMethodUsesTheSameGBuffer) {
    const scene::PreparedScene s = scene::prepare(small_scene());
    auto& g = gpu();
    const render::Frame deferred = g.renderer->render(s, {render::Method::deferred});
    const render::Frame reference = g.renderer->render(s, {render::Method::reference});
    ASSERT_EQ(deferred.gbuffer.position.size(), reference.gbuffer.position.size());
    EXPECT_EQ(deferred.gbuffer.position, reference.gbuffer.position);  // rasterisation is deterministic
    const test_support::Comparison c = compare_with_model(reference, s);
    EXPECT_LE(c.max_relative_error, 1e-7);  // only the float conversion of the output
    ASSERT_EQ(reference.passes.back().name, "reference");
}

// Catches: a pass timed between the wrong query slots (from the frame's start, say), the total
// read from the wrong slot, timestamps not made relative to the first, the tick period scaled
// wrongly. The passes tile the frame: slot k + 1 ends pass k and starts pass k + 1, so per frame
// the passes sum to the total exactly, and with two frames the medians are means, which sum the
// same way. No GPU time can exceed the wall time of the synchronous render() call around it.
TEST_F(DeferredVsModel, TimingsArePositiveMediansThatSumToTheTotal) {
    auto& g = gpu();
    const auto start = std::chrono::steady_clock::now();
    const render::Frame f = g.renderer->render(scene::prepare(small_scene()), {render::Method::deferred, 2, true, 1});
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(f.passes.size(), 3u);  // gbuffer, culling, lighting
    double sum = 0.0;
    for (const auto& p : f.passes) {
        EXPECT_GT(p.median_ms, 0.0) << p.name;
        EXPECT_LE(p.min_ms, p.median_ms);
        EXPECT_LE(p.median_ms, p.max_ms);
        EXPECT_DOUBLE_EQ(p.median_ms, 0.5 * (p.min_ms + p.max_ms)) << p.name;  // two frames
        sum += p.median_ms;
    }
    EXPECT_NEAR(f.total.median_ms, sum, 1e-9 * sum);
    EXPECT_LE(f.total.max_ms, wall_ms);
    EXPECT_EQ(f.frames, 2);
}

// Catches: the specular or the ambient term compiled out because rho_s or L_indirect has no red
// (the other tests use grey and white, where any channel stands for all three).
TEST_F(DeferredVsModel, SpecialisedForColouredSpecularAndAmbient) {
    scene::Scene s = small_scene();
    for (scene::Object& o : s.objects) o.material.specular = {0.0, 0.6, 0.3};
    s.shading.ambient = {0.0, 0.2, 0.1};
    expect_matches_model(s);
}

// Catches: the G-buffer's 16-bit reflectances decoded with the wrong scale (the model would read
// slightly different materials than the lighting pass, by less than the lighting tolerance).
// Stored as UNORM16, each value is within half a step, 0.5 / 65535, of the material's.
TEST_F(DeferredVsModel, GBufferHoldsTheMaterialsToTheirQuantisation) {
    const scene::Scene s = small_scene();
    const render::Frame f = gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    const double step = 0.5 / 65535.0 + 1e-7;  // + the float decode
    int covered = 0;
    for (size_t i = 0; i < f.gbuffer.albedo.size(); ++i) {
        if (f.gbuffer.position[i].w == 0.0f) continue;
        ++covered;
        bool matched = false;
        for (const scene::Object& o : s.objects) {
            bool same = std::abs(f.gbuffer.normal[i].w - o.material.shininess) == 0.0;
            for (int c = 0; c < 3; ++c) {
                same = same && std::abs(f.gbuffer.albedo[i][c] - o.material.albedo[c]) <= step;
                same = same && std::abs(f.gbuffer.specular[i][c] - o.material.specular[c]) <= step;
            }
            matched = matched || same;
        }
        ASSERT_TRUE(matched) << "pixel " << i << ": albedo " << f.gbuffer.albedo[i].r << " " << f.gbuffer.albedo[i].g << " "
                             << f.gbuffer.albedo[i].b;
    }
    EXPECT_GT(covered, 0);
}

// Catches: --gbuffer fp16 rendering fp32 after all (every test above would still pass). Half
// precision holds every stored coordinate exactly as a half; fp32 positions of this scene do not.
TEST_F(DeferredVsModel, HalfPrecisionGBufferHoldsHalves) {
    const scene::PreparedScene s = scene::prepare(small_scene());
    render::RenderOptions half{render::Method::deferred};
    half.gbuffer_fp16 = true;
    const render::Frame f16 = gpu().renderer->render(s, half);
    const render::Frame f32 = gpu().renderer->render(s, {render::Method::deferred});
    EXPECT_LT(f16.gbuffer_bytes_per_pixel, f32.gbuffer_bytes_per_pixel);
    const auto halves = [](const std::vector<glm::vec4>& texels) {
        size_t exact = 0;
        for (const glm::vec4& t : texels)
            for (int c = 0; c < 3; ++c) exact += glm::unpackHalf1x16(glm::packHalf1x16(t[c])) == t[c] ? 1 : 0;
        return exact;
    };
    const size_t channels = 3 * f16.gbuffer.position.size();
    EXPECT_EQ(halves(f16.gbuffer.position), channels);
    EXPECT_EQ(halves(f16.gbuffer.normal), channels);
    EXPECT_LT(halves(f32.gbuffer.position), channels / 2);  // the test can tell fp32 from fp16
}

}  // namespace
