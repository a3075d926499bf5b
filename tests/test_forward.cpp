// The forward path: flat, Gouraud and per-fragment Phong shading (the lecture's shading models).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/phong.h"
#include "model/raycast.h"
#include "scene/lights.h"
#include "scene/meshes.h"

namespace {

using test_support::barycentric;
using test_support::FloatMesh;
using test_support::gpu;
using test_support::gpu_mesh;
using test_support::small_scene;

class Forward : public test_support::GpuTest {};

using test_support::render_with;

// Max |a - b| over pixels covered in both, relative to the peak of b.
double relative_difference_where_both_cover(const render::Frame& a, const render::Frame& b, int& both) {
    double diff = 0, peak = 0;
    both = 0;
    for (size_t i = 0; i < a.color.size(); i += 4) {
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(a.color[i + c]) || !std::isfinite(b.color[i + c])) return INFINITY;  // max() skips NaN
        if (a.color[i + 3] == 0.0f || b.color[i + 3] == 0.0f) continue;
        ++both;
        for (int c = 0; c < 3; ++c) {
            peak = std::max(peak, double(b.color[i + c]));
            diff = std::max(diff, std::abs(double(a.color[i + c]) - double(b.color[i + c])));
        }
    }
    return peak > 0 ? diff / peak : diff;
}

TEST_F(Forward, PerFragmentPhongAgreesWithDeferred) {
    scene::Scene with_fog = small_scene(80, 56);
    with_fog.fog = {true, 3.0, 9.0, {0.2, 0.25, 0.3}};
    scene::Scene many = small_scene(80, 56);
    scene::LightGenerator g;
    g.count = 200;
    g.bounds_min = {-4, 0.2, -4};
    g.bounds_max = {4, 3, 4};
    g.intensity_min = 0.1;
    g.intensity_max = 0.5;
    many.light_generators = {g};
    many.shading.specular = scene::SpecularModel::blinn_phong;
    many.directional_lights.push_back({glm::normalize(glm::dvec3(-1, -2, -1)), {0.5, 0.5, 0.5}});
    for (const scene::Scene& input : {small_scene(80, 56), with_fog, many}) {
        const scene::PreparedScene s = scene::prepare(input);
        int both = 0;
        const double d = relative_difference_where_both_cover(render_with(s, render::Method::forward_phong),
                                                              render_with(s, render::Method::deferred), both);
        std::printf("forward-phong vs deferred: %.3g of peak over %d pixels\n", d, both);
        EXPECT_GT(both, 1000);
        EXPECT_LE(d, 1e-4);
    }
}

// Flat is the model at each triangle's first vertex; Gouraud interpolates the model at its three
// vertices. Checked on the pixels of a coarse sphere: each pixel's triangle is found from the
// surface point the G-buffer recorded there (well inside a triangle, away from its edges).
TEST_F(Forward, FlatAndGouraudEqualThePerVertexModel) {
    scene::Scene input = small_scene(96, 64);
    input.objects = {input.objects[1]};  // the sphere alone
    input.objects[0].tessellation = 8;
    input.objects[0].material.shininess = 16.0;
    const scene::PreparedScene prepared = scene::prepare(input);
    const scene::Scene& s = prepared.scene();
    const FloatMesh mesh = gpu_mesh(s.objects[0], s.camera.position);
    const auto vertex_model = [&](uint32_t v) {
        const model::Surface surf{mesh.positions[v], mesh.normals[v], s.objects[0].material.albedo,
                                  s.objects[0].material.specular, s.objects[0].material.shininess};
        return model::shade(surf, s);  // no fog in this scene: per-vertex = per-fragment here
    };
    const render::Frame deferred = render_with(prepared, render::Method::deferred);
    const render::Frame flat = render_with(prepared, render::Method::flat);
    const render::Frame gouraud = render_with(prepared, render::Method::gouraud);

    double peak = 0, flat_err = 0, gouraud_err = 0;
    int checked = 0;
    for (size_t i = 0; i < deferred.gbuffer.position.size(); ++i) {
        if (deferred.gbuffer.position[i].w == 0.0f) continue;
        const glm::dvec3 p = deferred.gbuffer.world_position(i);
        for (size_t t = 0; t < mesh.indices.size(); t += 3) {
            const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
            const glm::dvec3 w = barycentric(p, mesh.positions[a], mesh.positions[b], mesh.positions[c]);
            if (std::min({w.x, w.y, w.z}) < 0.02) continue;  // outside, or too near an edge to be sure
            const glm::dvec3 n =
                glm::normalize(glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]));
            if (std::abs(glm::dot(p - mesh.positions[a], n)) > 1e-5) continue;  // p is not on this triangle's plane
            const glm::dvec3 ca = vertex_model(a), cb = vertex_model(b), cc = vertex_model(c);
            const glm::dvec3 expected_gouraud = w.x * ca + w.y * cb + w.z * cc;
            for (int ch = 0; ch < 3; ++ch) {
                ASSERT_TRUE(std::isfinite(flat.color[4 * i + ch]) && std::isfinite(gouraud.color[4 * i + ch]));
                peak = std::max(peak, expected_gouraud[ch]);
                flat_err = std::max(flat_err, std::abs(flat.color[4 * i + ch] - ca[ch]));
                gouraud_err = std::max(gouraud_err, std::abs(gouraud.color[4 * i + ch] - expected_gouraud[ch]));
            }
            ++checked;
            break;
        }
    }
    std::printf("flat %.3g, gouraud %.3g of peak %.3g over %d pixels\n", flat_err / peak, gouraud_err / peak, peak,
                checked);
    EXPECT_GT(checked, 500);
    EXPECT_LE(flat_err / peak, 1e-4);
    EXPECT_LE(gouraud_err / peak, 1e-4);
}

// The lecture's failure case: a shiny sphere, coarse tessellation, and the light placed so that
// the highlight centre falls inside a triangle. Gouraud misses the highlight; it recovers as the
// tessellation rises.
double peak_luminance(const render::Frame& f) {
    double peak = 0;
    for (size_t i = 0; i < f.color.size(); i += 4) {
        const double sum = double(f.color[i]) + f.color[i + 1] + f.color[i + 2];
        if (!std::isfinite(sum)) return INFINITY;  // fails the ratios below, as it should
        peak = std::max(peak, sum);
    }
    return peak;
}

scene::Scene highlight_between_vertices(int tessellation) {
    // Large enough on screen that the per-fragment highlight (about 4 px across at m = 100) is
    // resolved by the pixel grid: otherwise sampling, not shading, decides the peak.
    scene::Scene s = small_scene(192, 192);
    s.objects = {s.objects[1]};
    s.objects[0].translation = glm::dvec3(0.0);
    s.objects[0].tessellation = tessellation;
    s.objects[0].material.shininess = 100.0;
    // The direction of the middle of a quad of the 8-segment sphere: between its rings at 45 and
    // 90 degrees and between its segments at 270 and 315 degrees. Camera and light along it put the
    // highlight centre there.
    const double phi = 67.5 * std::numbers::pi / 180.0, theta = 292.5 * std::numbers::pi / 180.0;
    const glm::dvec3 d(std::sin(phi) * std::cos(theta), std::cos(phi), -std::sin(phi) * std::sin(theta));
    s.camera.position = 3.0 * d;
    s.camera.target = glm::dvec3(0.0);
    s.shading.ambient = glm::dvec3(0.0);
    s.point_lights = {{3.0 * d, {4.0, 4.0, 4.0}, std::nullopt}};
    return s;
}

TEST_F(Forward, GouraudMissesAHighlightInsideATriangleAndRecovers) {
    // 8, 24, 72 and 216 segments all keep the highlight direction at the middle of a quad (the
    // worst case at every level), while the vertex spacing shrinks from 45 to 1.7 degrees.
    std::vector<double> ratios;
    for (int t : {8, 24, 72, 216}) {
        const scene::PreparedScene s = scene::prepare(highlight_between_vertices(t));
        const double phong = peak_luminance(render_with(s, render::Method::forward_phong));
        const double gouraud = peak_luminance(render_with(s, render::Method::gouraud));
        ratios.push_back(gouraud / phong);
        std::printf("tessellation %3d: Gouraud peak / Phong peak = %.3f\n", t, gouraud / phong);
    }
    EXPECT_LT(ratios.front(), 0.4);  // the highlight is lost: only the diffuse term remains
    EXPECT_GT(ratios.back(), 0.85);  // vertices close enough to sample the highlight
    for (size_t k = 1; k < ratios.size(); ++k) EXPECT_GE(ratios[k], ratios[k - 1] - 0.01);
}

// Convergence against the exact sphere (ray-cast ground truth): RMSE over the pixels both cover.
double rmse_against_exact(const render::Frame& f, const std::vector<glm::dvec4>& exact) {
    double sum = 0, peak = 0;
    int n = 0;
    for (size_t i = 0; i < exact.size(); ++i) {
        peak = std::max({peak, exact[i].r, exact[i].g, exact[i].b});
        if (exact[i].a == 0.0 || f.color[4 * i + 3] == 0.0f) continue;
        for (int c = 0; c < 3; ++c) sum += std::pow(f.color[4 * i + c] - exact[i][c], 2);
        n += 3;
    }
    return std::sqrt(sum / n) / peak;
}

TEST_F(Forward, FlatAndGouraudConvergeWithTessellation) {
    // From 16 segments on: at 8 the error is not yet in its asymptotic regime (measured: flat
    // 0.133 at 8, 0.136 at 16).
    const std::vector<int> levels = {16, 32, 64, 128, 256};
    std::vector<double> flat, gouraud;
    scene::Scene s = small_scene(128, 96);
    s.objects = {s.objects[1]};
    s.objects[0].material.shininess = 8.0;
    s.point_lights.push_back({{-3.0, 2.0, 3.0}, {3.0, 2.0, 1.0}, std::nullopt});
    const std::vector<glm::dvec4> exact = model::shade_exact(s, model::raycast_scene(s));
    for (int t : levels) {
        s.objects[0].tessellation = t;
        const scene::PreparedScene prepared = scene::prepare(s);
        flat.push_back(rmse_against_exact(render_with(prepared, render::Method::flat), exact));
        gouraud.push_back(rmse_against_exact(render_with(prepared, render::Method::gouraud), exact));
    }
    // Observed order between successive levels: log2(e(t) / e(2t)).
    for (size_t k = 0; k < levels.size(); ++k) {
        std::printf("tessellation %3d: flat %.3e, gouraud %.3e", levels[k], flat[k], gouraud[k]);
        if (k > 0)
            std::printf("   orders: flat %.2f, gouraud %.2f", std::log2(flat[k - 1] / flat[k]),
                        std::log2(gouraud[k - 1] / gouraud[k]));
        std::printf("\n");
    }
    for (size_t k = 1; k < levels.size(); ++k) {
        EXPECT_LT(flat[k], flat[k - 1]);
        EXPECT_LT(gouraud[k], gouraud[k - 1]);
    }
    const double flat_order = std::log2(flat[1] / flat[4]) / 3.0, gouraud_order = std::log2(gouraud[1] / gouraud[4]) / 3.0;
    std::printf("mean orders from 32 to 256: flat %.2f, gouraud %.2f\n", flat_order, gouraud_order);
    EXPECT_GT(flat_order, 0.8);
    EXPECT_GT(gouraud_order, 1.5);
}

}  // namespace
