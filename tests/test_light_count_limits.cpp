// Light counts around llvmpipe's loop limit: lavapipe stops a shader invocation's loops after
// LLVMPIPE_LOOP_LIMIT (65535) iterations in total, silently, so every pass that loops over lights
// is split into ranges of LIGHTS_PER_DISPATCH, one dispatch or draw each (shaders/shared.h).
// Every method is checked against the CPU double model at 65535, 65536, 70000 and 200000 lights.
//
// What it catches: before the split, every GPU method gave 65535/70000 of the light at 70000
// lights, and the tiled method lost lights where a coarse list overflowed. The scene's last light
// (the highest index, the first one a loop cut short drops) carries about two thirds of the
// light at the pixels it faces, and the dim lights before it the rest: a dropped range of dim lights
// or the last light is a few percent to 60% of the peak, far above the tolerance below.
//
// Tolerance, relative to the peak: the method's own (test_support::lighting_tolerance for the
// lighting pass, 1e-4 for the forward path, as in test_forward.cpp) plus
// N * 2^-24, the bound on the rounding of a float sum of N positive terms relative to the sum.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/phong.h"
#include "render/light_buffer.h"
#include "render/reference_shading.h"
#include "render/renderer.h"
#include "scene/lights.h"
#include "shared.h"

namespace {

using test_support::gpu;

class LightCountLimits : public test_support::GpuTest {};

// A plane and a sphere, N - 1 dim lights on a grid over them and a bright last light.
scene::Scene scene_with_lights(int count, double cutoff, bool fog = false) {
    scene::Scene s = test_support::small_scene(32, 20);
    // Fog is applied once to the sum (the lighting pass's last range) or weighs each range (forward).
    if (fog) s.fog = {true, 3.0, 9.0, {0.2, 0.25, 0.3}};
    s.objects[1].tessellation = 8;  // few vertices: the per-vertex model runs on the host
    s.attenuation.cutoff = cutoff;
    s.point_lights.clear();
    const int dim = count - 1, side = int(std::ceil(std::cbrt(double(dim))));
    for (int i = 0; i < dim; ++i) {
        const glm::dvec3 cell(i % side, (i / side) % side, i / (side * side));
        const glm::dvec3 p = glm::dvec3(-3.0, 1.5, -3.0) + cell * (glm::dvec3(6.0, 1.5, 6.0) / double(side));
        s.point_lights.push_back({p, glm::dvec3(1.5 / dim), std::nullopt});
    }
    s.point_lights.push_back({{1.5, 2.5, 1.5}, {3.0, 3.0, 3.0}, std::nullopt});
    return s;
}

double sum_rounding(int count) { return count * std::ldexp(1.0, -24); }

struct Error {
    double relative = 0;  // max |gpu - expected| over covered pixels and channels, over the peak
    int compared = 0, non_finite = 0;
};

// `expected` per pixel (NaN where it has none); only pixels the frame covers are compared.
Error error_against(const render::Frame& frame, const std::vector<glm::dvec3>& expected) {
    Error e;
    double peak = 0, worst = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        for (int c = 0; c < 3; ++c) e.non_finite += std::isfinite(frame.color[4 * i + c]) ? 0 : 1;
        if (frame.color[4 * i + 3] == 0.0f || std::isnan(expected[i].x)) continue;
        ++e.compared;
        for (int c = 0; c < 3; ++c) {
            peak = std::max(peak, expected[i][c]);
            worst = std::max(worst, std::abs(double(frame.color[4 * i + c]) - expected[i][c]));
        }
    }
    e.relative = peak > 0 ? worst / peak : INFINITY;
    return e;
}

// The model at every pixel of `g` (the same G-buffer the lighting read).
std::vector<glm::dvec3> model_per_pixel(const render::GBufferContents& g, const scene::Scene& prepared) {
    const std::vector<glm::dvec4> shaded = render::shade_reference(g, prepared);
    std::vector<glm::dvec3> out(shaded.size(), glm::dvec3(NAN));
    for (size_t i = 0; i < shaded.size(); ++i)
        if (shaded[i].a > 0) out[i] = glm::dvec3(shaded[i]);
    return out;
}

// Flat (the first vertex's model) or Gouraud (the vertices' model, interpolated), then fog at the
// pixel, at every pixel whose G-buffer point lies well inside one triangle; NaN elsewhere.
std::vector<glm::dvec3> per_vertex_model(const render::GBufferContents& g, const scene::Scene& prepared, bool flat) {
    std::vector<glm::dvec3> out(g.position.size(), glm::dvec3(NAN));
    for (const scene::Object& object : prepared.objects) {
        const test_support::FloatMesh mesh = test_support::gpu_mesh(object, prepared.camera.position);
        std::vector<glm::dvec3> at_vertex(mesh.positions.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v)
            at_vertex[v] = model::radiance_before_fog({mesh.positions[v], mesh.normals[v], object.material.albedo,
                                                       object.material.specular, object.material.shininess},
                                                      prepared);
        for (size_t i = 0; i < g.position.size(); ++i) {
            if (g.position[i].w == 0.0f) continue;
            const glm::dvec3 p = g.world_position(i);
            for (size_t t = 0; t < mesh.indices.size(); t += 3) {
                const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
                const glm::dvec3 w = test_support::barycentric(p, mesh.positions[a], mesh.positions[b], mesh.positions[c]);
                if (std::min({w.x, w.y, w.z}) < 0.02) continue;  // outside, or too near an edge to be sure
                const glm::dvec3 n = glm::normalize(
                    glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]));
                if (std::abs(glm::dot(p - mesh.positions[a], n)) > 1e-5) continue;  // not on this triangle
                const glm::dvec3 radiance =
                    flat ? at_vertex[a] : w.x * at_vertex[a] + w.y * at_vertex[b] + w.z * at_vertex[c];
                // Fog per fragment, at the pixel's own distance (forward.frag).
                const double f = model::fog_visibility(prepared.fog, glm::length(p - prepared.camera.position));
                out[i] = prepared.fog.enabled ? f * radiance + (1.0 - f) * prepared.fog.color : radiance;
                break;
            }
        }
    }
    return out;
}

void expect_every_method_matches_model(int count, double cutoff, bool fog = false) {
    const scene::PreparedScene s = scene::prepare(scene_with_lights(count, cutoff, fog));
    const scene::Scene& prepared = s.scene();
    const double lighting_tolerance = test_support::lighting_tolerance(prepared) + sum_rounding(count);
    const double forward_tolerance = 1e-4 + sum_rounding(count);

    const render::Frame naive = gpu().renderer->render(s, {render::Method::deferred_naive});
    const std::vector<glm::dvec3> exact = model_per_pixel(naive.gbuffer, prepared);
    render::RenderOptions tiled{render::Method::deferred};
    // A pool that holds every tile's whole list: the lists of up to `count` lights are copied,
    // and shaded, over several ranges (the default pool would send these tiles to a fallback).
    tiled.pool_entries = uint32_t(std::min<uint64_t>(uint64_t(naive.stats.tiles) * count, 1u << 24));
    const render::Frame deferred = gpu().renderer->render(s, tiled);

    struct Case {
        const char* name;
        render::Frame frame;
        std::vector<glm::dvec3> expected;
        double tolerance;
    };
    const Case cases[] = {
        {"deferred-naive", naive, exact, lighting_tolerance},
        {"deferred", deferred, exact, lighting_tolerance},
        {"forward-phong", gpu().renderer->render(s, {render::Method::forward_phong}), exact, forward_tolerance},
        {"flat", gpu().renderer->render(s, {render::Method::flat}), per_vertex_model(naive.gbuffer, prepared, true),
         forward_tolerance},
        {"gouraud", gpu().renderer->render(s, {render::Method::gouraud}), per_vertex_model(naive.gbuffer, prepared, false),
         forward_tolerance},
    };
    for (const Case& c : cases) {
        const Error e = error_against(c.frame, c.expected);
        std::printf("%d lights, cutoff %g, %s: %.3g of the peak over %d pixels (tolerance %.3g)\n", count, cutoff, c.name,
                    e.relative, e.compared, c.tolerance);
        EXPECT_EQ(e.non_finite, 0) << c.name;
        EXPECT_GT(e.compared, 100) << c.name;
        EXPECT_LE(e.relative, c.tolerance) << c.name;
    }

    // The statistics count what was evaluated: every light at every covered pixel for the naive
    // method; with ranges, the tiled method's lists hold no more than the lights.
    EXPECT_EQ(naive.stats.evaluated, naive.stats.covered_pixels * uint64_t(count));
    EXPECT_EQ(deferred.stats.overflow_tiles, 0);
    EXPECT_EQ(deferred.stats.coarse_list_tiles, 0);
    if (cutoff == 0) {
        EXPECT_EQ(deferred.stats.evaluated, naive.stats.evaluated);
        EXPECT_EQ(deferred.stats.max_lights_per_tile, count);
    }
    EXPECT_LE(deferred.stats.max_lights_per_tile, count);
    // Tiles go on past the first range where their lists are longer than it: every covered one
    // at full reach, some with ranges; none at one range.
    if (count <= int(LIGHTS_PER_DISPATCH))
        EXPECT_EQ(deferred.stats.continued_tiles, 0);
    else if (cutoff == 0)
        EXPECT_EQ(deferred.stats.continued_tiles, deferred.stats.covered_tiles);
    else
        EXPECT_GT(deferred.stats.continued_tiles, 0);
}

// Every light at full reach: every list is every light (the coarse lists overflow).
TEST_F(LightCountLimits, EveryMethodAt65535Lights) { expect_every_method_matches_model(65535, 0.0); }
TEST_F(LightCountLimits, EveryMethodAt65536Lights) { expect_every_method_matches_model(65536, 0.0); }
TEST_F(LightCountLimits, EveryMethodAt70000Lights) { expect_every_method_matches_model(70000, 0.0); }
TEST_F(LightCountLimits, EveryMethodAt200000Lights) { expect_every_method_matches_model(200000, 0.0); }
// With ranges (the culling's lists shorter than the lights but longer than one range), and fog.
TEST_F(LightCountLimits, EveryMethodAt70000LightsWithRangesAndFog) { expect_every_method_matches_model(70000, 1e-6, true); }

// More lights than one range holds, and lists that fit in one range everywhere (cutoff 4e-5) or in
// some tiles only (1e-5): the first range finishes every tile whose list ends there and lists
// the others, and the later ranges, dispatched over the listed tiles alone, shade those and leave
// the rest as they are. The image is deferred-naive's, bit for bit (the same lights in the same
// order; those out of range add exactly 0), fog included. Catches a pixel finished twice (fog
// applied again), one left unfinished (its sum without fog, its alpha the marker), and a later
// range that shades other tiles than the listed ones.
TEST_F(LightCountLimits, LaterRangesShadeOnlyTheTilesWhoseListsRunOn) {
    for (const double cutoff : {4e-5, 1e-5}) {
        const scene::PreparedScene s = scene::prepare(scene_with_lights(70000, cutoff, true));
        const render::Frame naive = gpu().renderer->render(s, {render::Method::deferred_naive});
        render::RenderOptions tiled{render::Method::deferred};
        tiled.pool_entries = 1u << 24;  // every list whole
        const render::Frame deferred = gpu().renderer->render(s, tiled);
        std::printf("70000 lights, cutoff %g: lists of up to %d lights, %d of %d covered tiles go on\n", cutoff,
                    deferred.stats.max_lights_per_tile, deferred.stats.continued_tiles, deferred.stats.covered_tiles);
        EXPECT_EQ(deferred.stats.overflow_tiles, 0);
        EXPECT_EQ(deferred.stats.coarse_list_tiles, 0);
        if (cutoff == 4e-5) {
            EXPECT_LE(deferred.stats.max_lights_per_tile, int(LIGHTS_PER_DISPATCH));
            EXPECT_EQ(deferred.stats.continued_tiles, 0);
        } else {
            EXPECT_GT(deferred.stats.max_lights_per_tile, int(LIGHTS_PER_DISPATCH));
            EXPECT_GT(deferred.stats.continued_tiles, 0);
            EXPECT_LT(deferred.stats.continued_tiles, deferred.stats.covered_tiles);
        }
        EXPECT_EQ(deferred.color, naive.color) << "cutoff " << cutoff;
    }
}

// The one dispatch that both counts and copies: 16384 candidates (every light, the coarse lists
// overflowed) walked twice, with the per-light loop over the tile's slice boxes. Catches a walk
// that passes the loop limit (lights dropped: the tiled image leaves the naive one).
TEST_F(LightCountLimits, OneDispatchCountsAndCopiesSixteenThousandCandidates) {
    const scene::PreparedScene s = scene::prepare(scene_with_lights(int(LIGHTS_PER_DISPATCH), 1e-6));
    const render::Frame naive = gpu().renderer->render(s, {render::Method::deferred_naive});
    render::RenderOptions tiled{render::Method::deferred};
    tiled.pool_entries = uint32_t(naive.stats.tiles) * LIGHTS_PER_DISPATCH;
    const render::Frame deferred = gpu().renderer->render(s, tiled);
    EXPECT_GT(deferred.stats.coarse_overflow_tiles, 0);
    EXPECT_EQ(deferred.stats.overflow_tiles, 0);
    EXPECT_EQ(deferred.stats.coarse_list_tiles, 0);
    EXPECT_EQ(deferred.color, naive.color);  // the same lights in the same order: bit for bit
}

// One range exactly, and one more light: the first split.
TEST(LightRanges, SplitAtTheBound) {
    EXPECT_EQ(render::light_ranges(0).size(), 1u);
    const auto one = render::light_ranges(LIGHTS_PER_DISPATCH);
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].range, glm::uvec4(0, LIGHTS_PER_DISPATCH, 1, 1));
    const auto two = render::light_ranges(LIGHTS_PER_DISPATCH + 1);
    ASSERT_EQ(two.size(), 2u);
    EXPECT_EQ(two[0].range, glm::uvec4(0, LIGHTS_PER_DISPATCH, 1, 0));
    EXPECT_EQ(two[1].range, glm::uvec4(LIGHTS_PER_DISPATCH, LIGHTS_PER_DISPATCH + 1, 0, 1));
    // Ranges cover [0, count) in order, none longer than the bound.
    for (uint32_t count : {1u, 65535u, 65536u, 70000u, 200000u}) {
        uint32_t next = 0;
        for (const shared::LightRange& r : render::light_ranges(count)) {
            EXPECT_EQ(r.range.x, next);
            EXPECT_LE(r.range.y - r.range.x, LIGHTS_PER_DISPATCH);
            next = r.range.y;
        }
        EXPECT_EQ(next, count);
    }
}

}  // namespace
