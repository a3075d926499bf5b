// The failure-case suite (docs/failure-cases.md): each case renders a small scene with validation
// on and asserts what must hold. Where the failure is a property of the method (flat's facets,
// Gouraud's Mach bands, light past the terminator) the test computes the predicted image in double
// from the model at the vertices, checks the GPU image against it per pixel, and checks that the
// failure appears with the predicted size. Where it is not (far from the origin, intensities at
// the limits, odd sizes, degenerate normals, the light inside a surface), everything must stay
// finite and within the method's tolerance of the CPU double model on the same G-buffer.
//
// Tolerances, relative to the image peak, as the other GPU tests derive them: the lighting pass
// test_support::lighting_tolerance (docs/model.md); the forward path 1e-4 (test_forward.cpp:
// forward Phong against the model, flat and Gouraud against the per-vertex model). A first
// difference of two pixels each within t of the truth is within 2t of it, a second difference 4t.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "bench/metrics.h"
#include "gpu_test_support.h"
#include "model/phong.h"
#include "model/raycast.h"
#include "render/reference_shading.h"
#include "scene/lights.h"
#include "scene/meshes.h"
#include "scene/scene_file.h"
#include "shared.h"

namespace {

using glm::dvec3;
using render::Method;
using test_support::gpu;

class FailureCases : public test_support::GpuTest {};

constexpr double forward_tolerance = 1e-4;
constexpr Method every_method[] = {Method::flat, Method::gouraud, Method::forward_phong, Method::deferred_naive,
                                   Method::deferred};

scene::Scene load_file(const std::string& name) {
    return scene::load_scene_file((std::filesystem::path(SHADELAB_TEST_SCENES) / name).string());
}

// Prepared as the renderer takes it: the model then sees the same lights.
scene::PreparedScene load(const std::string& name) { return scene::prepare(load_file(name)); }

using test_support::render_with;

double luminance(dvec3 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

int non_finite(const render::Frame& f) {
    int n = 0;
    for (float v : f.color) n += std::isfinite(v) ? 0 : 1;
    return n;
}

dvec3 rgb(const render::Frame& f, size_t i) { return {f.color[4 * i], f.color[4 * i + 1], f.color[4 * i + 2]}; }

// The per-vertex methods' image predicted in double: the model at the vertices of the float mesh
// the GPU draws, flat taking each triangle's first (provoking) vertex, Gouraud interpolating the
// three with the barycentric coordinates of the pixel's G-buffer point; fog per pixel. `triangle`
// gets the index of the triangle (over all objects) the pixel lies in. NaN and -1 where the
// point lies within `margin` (barycentric) of an edge, where rounding could pick either side.
struct PerVertexImage {
    std::vector<dvec3> color;
    std::vector<int> triangle;
};
PerVertexImage per_vertex_image(const render::GBufferContents& g, const scene::Scene& prepared, bool flat, double margin) {
    PerVertexImage out{std::vector<dvec3>(g.position.size(), dvec3(NAN)), std::vector<int>(g.position.size(), -1)};
    int first_triangle = 0;
    for (const scene::Object& object : prepared.objects) {
        const test_support::FloatMesh mesh = test_support::gpu_mesh(object, prepared.camera.position);
        std::vector<dvec3> at_vertex(mesh.positions.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v)
            at_vertex[v] = model::radiance_before_fog({mesh.positions[v], mesh.normals[v], object.material.albedo,
                                                       object.material.specular, object.material.shininess},
                                                      prepared);
        for (size_t i = 0; i < g.position.size(); ++i) {
            if (g.position[i].w == 0.0f || out.triangle[i] >= 0) continue;
            const dvec3 p = g.world_position(i);
            for (size_t t = 0; t < mesh.indices.size(); t += 3) {
                const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
                const dvec3 w = test_support::barycentric(p, mesh.positions[a], mesh.positions[b], mesh.positions[c]);
                if (std::min({w.x, w.y, w.z}) < -margin) continue;
                const dvec3 n = glm::normalize(
                    glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]));
                if (std::abs(glm::dot(p - mesh.positions[a], n)) > 1e-5) continue;  // not on this triangle's plane
                out.triangle[i] = first_triangle + int(t / 3);
                if (std::min({w.x, w.y, w.z}) < margin) break;  // on an edge: which side is rounding's choice
                const dvec3 radiance = flat ? at_vertex[a] : w.x * at_vertex[a] + w.y * at_vertex[b] + w.z * at_vertex[c];
                const double f = model::fog_visibility(prepared.fog, glm::length(p - prepared.camera.position));
                out.color[i] = prepared.fog.enabled ? f * radiance + (1.0 - f) * prepared.fog.color : radiance;
                break;
            }
        }
        first_triangle += int(mesh.indices.size() / 3);
    }
    return out;
}

// Max |gpu - expected| over the pixels where `expected` is a number, relative to its peak.
double relative_error(const render::Frame& f, const std::vector<dvec3>& expected, double* peak_out = nullptr) {
    double peak = 0, err = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        if (std::isnan(expected[i].x)) continue;
        for (int c = 0; c < 3; ++c) {
            peak = std::max(peak, expected[i][c]);
            const double d = std::abs(double(f.color[4 * i + c]) - expected[i][c]);
            err = std::max(err, std::isfinite(d) ? d : INFINITY);
        }
    }
    if (peak_out) *peak_out = peak;
    return err / peak;
}

std::vector<dvec3> model_image(const render::GBufferContents& g, const scene::Scene& prepared) {
    const std::vector<glm::dvec4> shaded = render::shade_reference(g, prepared);
    std::vector<dvec3> out(shaded.size(), dvec3(NAN));
    for (size_t i = 0; i < shaded.size(); ++i)
        if (shaded[i].a > 0) out[i] = dvec3(shaded[i]);
    return out;
}

// Screen-space differences of luminance along rows and columns, split by whether the stencil
// stays inside one triangle or crosses an edge: the first difference (the gradient times a
// pixel) and the second (the jump of the gradient from one pixel to the next). Only stencils whose
// pixels all have a triangle and a value in every image of `valid` count.
struct Differences {
    double first_inside = 0, first_across = 0, second_inside = 0, second_across = 0;
};
Differences differences(const std::vector<double>& lum, int w, int h, const std::vector<int>& triangle,
                        const std::vector<char>& valid) {
    Differences d;
    const auto visit = [&](int i0, int i1, int i2) {
        if (!valid[i0] || !valid[i1]) return;
        const bool across1 = triangle[i0] != triangle[i1];
        const double first = std::abs(lum[i1] - lum[i0]);
        (across1 ? d.first_across : d.first_inside) = std::max(across1 ? d.first_across : d.first_inside, first);
        if (i2 < 0 || !valid[i2]) return;
        const bool across2 = across1 || triangle[i1] != triangle[i2];
        const double second = std::abs(lum[i2] - 2.0 * lum[i1] + lum[i0]);
        (across2 ? d.second_across : d.second_inside) = std::max(across2 ? d.second_across : d.second_inside, second);
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x + 1 < w; ++x) visit(y * w + x, y * w + x + 1, x + 2 < w ? y * w + x + 2 : -1);
    for (int y = 0; y + 1 < h; ++y)
        for (int x = 0; x < w; ++x) visit(y * w + x, (y + 1) * w + x, y + 2 < h ? (y + 2) * w + x : -1);
    return d;
}

std::vector<double> luminances(const render::Frame& f) {
    std::vector<double> out(f.color.size() / 4);
    for (size_t i = 0; i < out.size(); ++i) out[i] = luminance(rgb(f, i));
    return out;
}
std::vector<double> luminances(const std::vector<dvec3>& image) {
    std::vector<double> out(image.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = luminance(image[i]);
    return out;
}

// ---- Mach bands and facets ------------------------------------------------------------------------
//
// A diffuse floor seen straight down (the image plane parallel to the floor, so perspective-correct
// interpolation is affine in screen space), 8 x 8 quads of about 22 px, a light 2.5 above it.
// Predicted: flat is constant over each triangle and jumps at its edges by the difference of two
// vertices' values, about |grad L| h, against |grad L| per pixel for per-fragment Phong: C0 breaks.
// Gouraud is linear over each triangle: continuous (its first difference no larger than Phong's),
// its gradient constant inside a triangle and jumping at the edges by about L'' h, against
// L'' per pixel for Phong (second differences), so about the length of the linear pieces in pixels
// (the diagonal splits a quad's rows: about 11 px) times Phong's: the jump the eye sees as Mach bands.
// Catches: flat interpolating (no jumps), Gouraud not interpolating (jumps), the wrong provoking vertex.
TEST_F(FailureCases, MachBandsAndFlatFacetsOnAFloor) {
    const scene::PreparedScene prepared = load("failure_mach_bands.json");
    const scene::Scene& s = prepared.scene();
    const render::Frame deferred = render_with(prepared, Method::deferred_naive);
    const render::Frame flat = render_with(prepared, Method::flat), gouraud = render_with(prepared, Method::gouraud),
                        phong = render_with(prepared, Method::forward_phong);
    const PerVertexImage flat_expected = per_vertex_image(deferred.gbuffer, s, true, 1e-4);
    const PerVertexImage gouraud_expected = per_vertex_image(deferred.gbuffer, s, false, 1e-4);
    const std::vector<dvec3> model = model_image(deferred.gbuffer, s);
    double peak = 0;
    EXPECT_LE(relative_error(flat, flat_expected.color, &peak), forward_tolerance);
    EXPECT_LE(relative_error(gouraud, gouraud_expected.color), forward_tolerance);
    EXPECT_LE(relative_error(phong, model), forward_tolerance);
    for (const render::Frame* f : {&flat, &gouraud, &phong}) EXPECT_EQ(non_finite(*f), 0);

    std::vector<char> valid(model.size());
    int n_valid = 0;
    for (size_t i = 0; i < valid.size(); ++i) {
        valid[i] = !std::isnan(flat_expected.color[i].x) && !std::isnan(gouraud_expected.color[i].x) &&
                   !std::isnan(model[i].x) && flat.color[4 * i + 3] > 0 && gouraud.color[4 * i + 3] > 0;
        n_valid += valid[i];
    }
    ASSERT_GT(n_valid, 14000);  // 160 x 90 = 14400, less the few points on an edge
    const std::vector<int>& tri = gouraud_expected.triangle;
    const int w = s.width, h = s.height;
    const double lpeak = luminance(dvec3(peak));
    const auto rel = [&](Differences d) {
        return Differences{d.first_inside / lpeak, d.first_across / lpeak, d.second_inside / lpeak,
                           d.second_across / lpeak};
    };
    const Differences f_gpu = rel(differences(luminances(flat), w, h, tri, valid));
    const Differences f_pred = rel(differences(luminances(flat_expected.color), w, h, tri, valid));
    const Differences g_gpu = rel(differences(luminances(gouraud), w, h, tri, valid));
    const Differences g_pred = rel(differences(luminances(gouraud_expected.color), w, h, tri, valid));
    const Differences p_gpu = rel(differences(luminances(phong), w, h, tri, valid));
    const Differences p_model = rel(differences(luminances(model), w, h, tri, valid));
    const auto print = [](const char* name, Differences d) {
        std::printf("%-22s first difference inside %.3g, across edges %.3g; second inside %.3g, across %.3g\n", name,
                    d.first_inside, d.first_across, d.second_inside, d.second_across);
    };
    print("flat (GPU)", f_gpu);
    print("flat (predicted)", f_pred);
    print("gouraud (GPU)", g_gpu);
    print("gouraud (predicted)", g_pred);
    print("forward-phong (GPU)", p_gpu);
    print("phong (model)", p_model);
    const double phong_first = std::max(p_model.first_inside, p_model.first_across);
    const double phong_second = std::max(p_model.second_inside, p_model.second_across);
    std::printf("flat jump / Phong's largest step %.1f; Gouraud gradient jump / Phong's %.1f\n",
                f_gpu.first_across / phong_first, g_gpu.second_across / phong_second);

    // Flat: constant inside a triangle, the predicted jumps at its edges.
    EXPECT_EQ(f_gpu.first_inside, 0.0);
    EXPECT_NEAR(f_gpu.first_across, f_pred.first_across, 2 * forward_tolerance);
    EXPECT_GT(f_gpu.first_across, 5.0 * phong_first);  // h / pixel = 22: the facets are visible
    // Gouraud: continuous, the gradient steps at edges only, by the predicted amount.
    EXPECT_LE(std::max(g_gpu.first_inside, g_gpu.first_across), 1.2 * phong_first);
    EXPECT_LE(g_gpu.second_inside, 4 * forward_tolerance);  // affine inside a triangle: rounding only
    EXPECT_NEAR(g_gpu.second_across, g_pred.second_across, 4 * forward_tolerance);
    EXPECT_GT(g_gpu.second_across, 5.0 * phong_second);
    // Per-fragment Phong: smooth, its differences those of the model.
    EXPECT_NEAR(std::max(p_gpu.second_inside, p_gpu.second_across), phong_second, 4 * forward_tolerance);
}

// ---- the terminator -------------------------------------------------------------------------------
//
// A sphere lit from behind its right side: the terminator (n.l = 0) crosses the visible disk, with
// the highlight of m = 8 beside it. The lecture: diffuse and specular only where n.l > 0, so a
// per-pixel method shows exactly the ambient term beyond the terminator, and, because the model
// multiplies the specular term by n.l too, its radiance falls to 0 continuously as n.l -> 0. Flat
// and Gouraud decide n.l at the vertices: a triangle across the terminator carries its lit vertices'
// light past it (Gouraud, by up to a triangle) or leaves a lit part dark (flat).
// Catches: specular without the n.l > 0 test, or n.l clamped after the specular term is added.
TEST_F(FailureCases, NothingPastTheTerminatorPerPixelAndLightLeaksPerVertex) {
    const scene::PreparedScene prepared = load("failure_terminator.json");
    const scene::Scene& s = prepared.scene();
    const dvec3 light = s.point_lights[0].position;
    const render::Frame naive = render_with(prepared, Method::deferred_naive);
    const std::vector<dvec3> model = model_image(naive.gbuffer, s);
    const scene::Material& mat = s.objects[0].material;
    const dvec3 ambient = s.shading.alpha * mat.albedo * s.shading.ambient;
    const auto n_dot_l = [&](size_t i) {
        const dvec3 p = naive.gbuffer.world_position(i), n = glm::normalize(dvec3(naive.gbuffer.normal[i]));
        return glm::dot(n, glm::normalize(light - p));
    };
    double peak = 0;
    relative_error(naive, model, &peak);
    for (Method m : {Method::deferred_naive, Method::deferred, Method::forward_phong}) {
        SCOPED_TRACE(render::method_name(m));
        const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
        EXPECT_EQ(non_finite(f), 0);
        EXPECT_LE(relative_error(f, model),
                  m == Method::forward_phong ? forward_tolerance : test_support::lighting_tolerance(s));
        double beyond = 0, just_inside = 0;
        int dark = 0;
        for (size_t i = 0; i < model.size(); ++i) {
            if (std::isnan(model[i].x)) continue;
            const double nl = n_dot_l(i);
            const double direct = std::abs(luminance(rgb(f, i) - ambient));
            if (nl < -1e-4) {  // beyond: float cannot move n.l by 1e-4
                ++dark;
                beyond = std::max(beyond, direct);
            } else if (nl > 0 && nl < 0.02) {
                just_inside = std::max(just_inside, direct);
            }
        }
        std::printf("%s: %d px beyond the terminator, direct light there %.3g of the peak; within n.l < 0.02 %.3g\n",
                    render::method_name(m).c_str(), dark, beyond / peak, just_inside / peak);
        EXPECT_GT(dark, 500);
        EXPECT_LE(beyond, 1e-6 * peak);  // only the rounding of the ambient term
        // C0 at the terminator: each term is at most n.l * att * L * (beta rho + gamma rho_s).
        const double r_min = glm::length(light) - 1.0;
        const double bound =
            0.02 * s.point_lights[0].color.r / (r_min * r_min) * (s.shading.beta * mat.albedo.r + s.shading.gamma);
        EXPECT_LE(just_inside, bound);
    }
    for (bool flat : {true, false}) {
        SCOPED_TRACE(flat ? "flat" : "gouraud");
        const render::Frame f = render_with(prepared, flat ? Method::flat : Method::gouraud);
        const PerVertexImage expected = per_vertex_image(naive.gbuffer, s, flat, 0.02);
        EXPECT_EQ(non_finite(f), 0);
        EXPECT_LE(relative_error(f, expected.color), forward_tolerance);
        double leak = 0, predicted = 0;
        for (size_t i = 0; i < model.size(); ++i) {
            if (std::isnan(expected.color[i].x) || n_dot_l(i) >= -1e-4) continue;
            leak = std::max(leak, luminance(rgb(f, i) - ambient));
            predicted = std::max(predicted, luminance(expected.color[i] - ambient));
        }
        std::printf("%s: light past the terminator %.3g of the peak (predicted %.3g)\n", flat ? "flat" : "gouraud",
                    leak / peak, predicted / peak);
        EXPECT_NEAR(leak / peak, predicted / peak, 2 * forward_tolerance);
        EXPECT_GT(leak, 0.01 * peak);  // the failure appears: a 30-degree triangle lets it through
    }
}

// ---- a light inside a surface ---------------------------------------------------------------------
//
// First a light at the centre of the sphere alone: every point of the sphere has n.l = -1, so it
// stays at its ambient term in every method, while the floor around it is lit (there are no shadows
// in the model). Then a light in the floor's plane (n.l = 0 on the floor, r -> 0 near it) and one
// under the floor: the floor's top stays at its ambient term, and the sphere is lit from below
// through the floor, as the model says. Ambient here is alpha rho L_indirect with rho as the method
// holds it: the G-buffer's 16-bit rho is within 0.5/65535 of the material's, so within
// alpha L_indirect 0.5/65535 = 2.4e-7 of it; 3e-7 adds float rounding.
// Catches: |n.l| instead of max(n.l, 0) (two-sided lighting), a NaN from r = 0 or n.l = 0.
TEST_F(FailureCases, LightInsideTheSphereAndInTheFloor) {
    const scene::Scene all = load_file("failure_light_inside.json");
    constexpr double ambient_tolerance = 3e-7;
    for (int part : {0, 1}) {
        scene::Scene lights = all;
        if (part == 0)
            lights.point_lights = {all.point_lights[0]};
        else
            lights.point_lights = {all.point_lights[1], all.point_lights[2]};
        const scene::PreparedScene prepared = scene::prepare(lights);
        const scene::Scene& s = prepared.scene();
        const int dark_object = part == 0 ? 1 : 0;  // the sphere, then the floor
        SCOPED_TRACE(part == 0 ? "light inside the sphere" : "lights in and under the floor");
        const render::Frame naive = render_with(prepared, Method::deferred_naive);
        const std::vector<dvec3> model = model_image(naive.gbuffer, s);
        // Told apart by their albedo in green: 0.3 on the sphere, 0.6 on the floor.
        const auto on_dark_object = [&](size_t i) {
            return !std::isnan(model[i].x) && (naive.gbuffer.albedo[i].g < 0.45f) == (dark_object == 1);
        };
        const dvec3 ambient = s.shading.alpha * s.objects[dark_object].material.albedo * s.shading.ambient;
        int dark_pixels = 0;
        double lit_peak = 0;
        for (size_t i = 0; i < model.size(); ++i) {
            if (on_dark_object(i))
                ++dark_pixels;
            else if (!std::isnan(model[i].x))
                lit_peak = std::max(lit_peak, luminance(model[i]));
        }
        ASSERT_GT(dark_pixels, 300);
        EXPECT_GT(lit_peak, 10.0 * luminance(ambient));  // the other object is lit
        for (Method m : every_method) {
            SCOPED_TRACE(render::method_name(m));
            const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
            EXPECT_EQ(non_finite(f), 0);
            double dark_error = 0;
            for (size_t i = 0; i < model.size(); ++i)
                if (on_dark_object(i)) dark_error = std::max(dark_error, glm::length(rgb(f, i) - ambient));
            std::printf("%s, %s: %d px at %.3g from their ambient term\n",
                        part == 0 ? "inside the sphere" : "in/under the floor", render::method_name(m).c_str(), dark_pixels,
                        dark_error);
            EXPECT_LE(dark_error, ambient_tolerance);
            if (m == Method::deferred_naive || m == Method::deferred || m == Method::forward_phong) {
                EXPECT_LE(relative_error(f, model),
                          m == Method::forward_phong ? forward_tolerance : test_support::lighting_tolerance(s));
            }
        }
    }
}

// ---- zero and opposite vertex normals -------------------------------------------------------------
//
// Normals that the C++ API takes as given (the glTF importer recomputes zero and non-finite ones:
// GltfImportTest.ZeroLengthAndNanNormalsRecomputedWithWarning). A quad whose vertex normals are
// all zero: no direction to light, the ambient term only (docs/model.md), in every method. A quad
// whose normals are +y on one side and -y on the other: the interpolated normal passes through
// zero half-way across; renormalised it is +y before and -y after, so the far half is dark.
// Catches: a NaN from normalising a zero vector (in the G-buffer, the forward fragment or vertex).
TEST_F(FailureCases, ZeroAndOppositeVertexNormals) {
    scene::Scene s = test_support::small_scene(96, 64);
    s.camera.position = {0.0, 4.0, 3.0};
    s.camera.target = {0.0, 0.0, 0.0};
    const auto quad = [](double x0, double ny0, double ny1) {
        auto mesh = std::make_shared<scene::TriangleMesh>();
        mesh->positions = {{x0, 0, -1}, {x0 + 2, 0, -1}, {x0 + 2, 0, 1}, {x0, 0, 1}};
        mesh->normals = {{0, ny0, 0}, {0, ny1, 0}, {0, ny1, 0}, {0, ny0, 0}};
        mesh->indices = {0, 1, 2, 0, 2, 3};
        scene::Object o;
        o.kind = scene::MeshKind::triangles;
        o.mesh = mesh;
        o.material = {{0.6, 0.6, 0.6}, {0.5, 0.5, 0.5}, 8.0};
        return o;
    };
    s.objects = {quad(-2.1, 0.0, 0.0), quad(0.1, 1.0, -1.0)};
    s.point_lights = {{{0.0, 2.0, 0.5}, {4.0, 4.0, 4.0}, std::nullopt}};
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame naive = render_with(prepared, Method::deferred_naive);
    const std::vector<dvec3> model = model_image(naive.gbuffer, prepared.scene());
    const dvec3 ambient = s.shading.alpha * s.objects[0].material.albedo * s.shading.ambient;
    int zero_quad = 0, lit = 0, dark = 0;
    for (size_t i = 0; i < model.size(); ++i) {
        if (std::isnan(model[i].x)) continue;
        const double x = naive.gbuffer.world_position(i).x;
        zero_quad += x < 0 ? 1 : 0;
        lit += x > 0.1 && x < 1.0 ? 1 : 0;
        dark += x > 1.2 ? 1 : 0;
    }
    ASSERT_GT(zero_quad, 300);
    ASSERT_GT(lit, 100);
    ASSERT_GT(dark, 100);
    for (Method m : every_method) {
        SCOPED_TRACE(render::method_name(m));
        const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
        EXPECT_EQ(non_finite(f), 0);
        double zero_error = 0, dark_error = 0, per_pixel_error = 0, peak = 0;
        for (size_t i = 0; i < model.size(); ++i) {
            if (std::isnan(model[i].x)) continue;
            const double x = naive.gbuffer.world_position(i).x;
            peak = std::max({peak, model[i].r, model[i].g, model[i].b});
            if (x < 0) zero_error = std::max(zero_error, glm::length(rgb(f, i) - ambient));
            // Per pixel, away from the midline x = 1.1, where the sign of a normal of length ~1e-7 is rounding's.
            if (x > 1.2 && m != Method::gouraud && m != Method::flat)
                dark_error = std::max(dark_error, glm::length(rgb(f, i) - ambient));
            if (x > 0 && std::abs(x - 1.1) > 1e-3)
                per_pixel_error = std::max(per_pixel_error, glm::length(rgb(f, i) - model[i]));
        }
        std::printf("%s: zero normals %.3g from ambient; beyond the normals' zero %.3g; per pixel %.3g of the peak\n",
                    render::method_name(m).c_str(), zero_error, dark_error, per_pixel_error / peak);
        EXPECT_LE(zero_error, 1e-7);
        EXPECT_LE(dark_error, 1e-7);
        if (m != Method::flat && m != Method::gouraud) {
            EXPECT_LE(per_pixel_error / peak,
                      m == Method::forward_phong ? forward_tolerance : test_support::lighting_tolerance(s));
        }
    }
}

// ---- fog start = end ------------------------------------------------------------------------------
//
// The linear formula divides by zero; the convention is a hard step (f = 1 closer than d_start,
// 0 from it on). In every method, every pixel whose surface is farther than d_start is exactly the
// fog colour (0 L + 1 c), and every nearer pixel has no fog at all. Pixels within 1e-4 of d_start
// are left out: the float distance may round to either side.
// Catches: the 0/0 (NaN) of the formula, the step applied per vertex in flat or Gouraud.
TEST_F(FailureCases, FogStartEqualsEndIsAHardStepInEveryMethod) {
    scene::Scene file = load_file("failure_fog_step.json");
    const scene::PreparedScene prepared = scene::prepare(file);
    const scene::Scene& s = prepared.scene();
    file.fog.enabled = false;
    const scene::PreparedScene clear = scene::prepare(file);
    const render::Frame naive = render_with(prepared, Method::deferred_naive);
    const std::vector<dvec3> model = model_image(naive.gbuffer, s);
    int fogged = 0, near = 0;
    for (Method m : every_method) {
        SCOPED_TRACE(render::method_name(m));
        const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
        const render::Frame without = render_with(clear, m);
        EXPECT_EQ(non_finite(f), 0);
        fogged = near = 0;
        double fog_error = 0, clear_error = 0;
        for (size_t i = 0; i < model.size(); ++i) {
            if (naive.gbuffer.position[i].w == 0.0f) {  // the sky: the fog colour too
                fog_error = std::max(fog_error, glm::length(rgb(f, i) - dvec3(glm::vec3(s.fog.color))));
                continue;
            }
            const double d = glm::length(naive.gbuffer.world_position(i) - s.camera.position);
            if (std::abs(d - s.fog.start) < 1e-4) continue;
            if (d > s.fog.start) {
                ++fogged;
                fog_error = std::max(fog_error, glm::length(rgb(f, i) - dvec3(glm::vec3(s.fog.color))));
            } else {
                ++near;
                clear_error = std::max(clear_error, glm::length(rgb(f, i) - rgb(without, i)));
            }
        }
        std::printf("%s: %d px past the step, %.3g from the fog colour; %d px before it, %.3g from the fog-free image\n",
                    render::method_name(m).c_str(), fogged, fog_error, near, clear_error);
        EXPECT_EQ(fog_error, 0.0);
        EXPECT_EQ(clear_error, 0.0);
        if (m == Method::deferred_naive || m == Method::deferred) {
            EXPECT_LE(relative_error(f, model), test_support::lighting_tolerance(s));
        }
    }
    EXPECT_GT(fogged, 500);
    EXPECT_GT(near, 500);
}

// ---- far from the origin, fp32 and fp16 ----------------------------------------------------------
//
// The small scene moved 10^4 and 10^6 units away (objects, lights and camera). The GPU works
// camera-relative (the camera subtracted in double before the rounding to float), so the image is
// the one at the origin: the same float inputs, up to the double rounding of the world positions
// (1.2e-10 at 10^6, far below a float step of the camera-relative ones). In fp16 the G-buffer
// rounds camera-relative positions to 11 bits (a spacing of 2^-8 at 4 to 8 units): a difference
// against fp32 of the same size at every offset, and the model on the same G-buffer still within
// the lighting tolerance.
// Catches: positions or lights rounded to float in world space (10^6 has a float spacing of 0.0625).
TEST_F(FailureCases, FarFromTheOriginInFp32AndFp16) {
    const scene::Scene origin = test_support::small_scene(64, 48);
    double fp16_vs_fp32_at_origin = 0;
    std::vector<float> at_origin[2];
    for (double offset : {0.0, 1e4, 1e6}) {
        scene::Scene s = origin;
        const dvec3 o(offset, 0.5 * offset, -offset);
        for (scene::Object& obj : s.objects) obj.translation += o;
        for (scene::PointLight& l : s.point_lights) l.position += o;
        s.camera.position += o;
        s.camera.target += o;
        s.camera.near_plane = 0.1;
        render::Frame frames[2];
        for (bool fp16 : {false, true}) {
            SCOPED_TRACE(fp16 ? "fp16" : "fp32");
            const scene::PreparedScene prepared = scene::prepare(s);
            frames[fp16] = render_with(prepared, Method::deferred, fp16);
            const render::Frame& f = frames[fp16];
            EXPECT_EQ(f.gbuffer_fp16, fp16);
            const test_support::Comparison c = test_support::compare_with_model(f, prepared);
            EXPECT_EQ(c.non_finite, 0);
            EXPECT_GT(c.covered_pixels, 1000);
            EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(s));
            if (offset == 0.0) at_origin[fp16] = f.color;
            double vs_origin = 0, peak = 0;
            for (size_t i = 0; i < f.color.size(); ++i) {
                peak = std::max(peak, double(at_origin[fp16][i]));
                vs_origin = std::max(vs_origin, std::abs(double(f.color[i]) - at_origin[fp16][i]));
            }
            std::printf("offset %g %s: %.3g from the model, %.3g from the image at the origin\n", offset,
                        fp16 ? "fp16" : "fp32", c.max_relative_error, vs_origin / peak);
            EXPECT_LE(vs_origin, 1e-6 * peak);
        }
        double diff = 0, peak = 0;
        for (size_t i = 0; i < frames[0].color.size(); ++i) {
            peak = std::max(peak, double(frames[0].color[i]));
            diff = std::max(diff, std::abs(double(frames[1].color[i]) - frames[0].color[i]));
        }
        if (offset == 0.0) fp16_vs_fp32_at_origin = diff / peak;
        std::printf("offset %g: fp16 G-buffer against fp32: %.3g of the peak\n", offset, diff / peak);
        EXPECT_NEAR(diff / peak, fp16_vs_fp32_at_origin, 1e-6);
        EXPECT_GT(diff / peak, 1e-4);  // fp16 is visible: the test tells the two apart
        if (offset == 1e6) {           // and fp32 positions lie on the exact surfaces, as at the origin
            const std::vector<model::RayHit> hits = model::raycast_scene(s);
            double gap = 0;
            int compared = 0;
            for (size_t i = 0; i < hits.size(); ++i) {
                if (!hits[i].hit || frames[0].gbuffer.position[i].w == 0.0f) continue;
                if (hits[i].surface.albedo != s.objects[0].material.albedo) continue;  // the floor: no tessellation error
                if (glm::length(dvec3(frames[0].gbuffer.albedo[i]) - hits[i].surface.albedo) > 1.0 / 255.0) continue;
                ++compared;
                gap = std::max(gap, glm::length(frames[0].gbuffer.world_position(i) - hits[i].surface.position));
            }
            std::printf("offset 1e6 fp32: floor positions within %.3g of the exact surface over %d px\n", gap, compared);
            EXPECT_GT(compared, 500);
            EXPECT_LE(gap, 1e-5);
        }
    }
}

// ---- intensities at the scene file's limits -------------------------------------------------------
//
// alpha = beta = gamma = 1e6, L_indirect = 1e12 and 1002 lights of 1e12 (the file's limits), one 0.1
// above the floor: a peak of about 1.6e20. The limits keep the worst case finite in float: at most 1e6
// lights x 1e12 x 1e8 (1/r^2 at r = 1e-4) x 2e6 (beta + gamma) = 2e32 < 3.4e38.
// Catches: an intermediate that overflows float (L * att squared, say) where the result does not.
TEST_F(FailureCases, IntensitiesAtTheLimitsStayFinite) {
    const scene::PreparedScene prepared = load("failure_intensity_limit.json");
    const scene::Scene& s = prepared.scene();
    const render::Frame naive = render_with(prepared, Method::deferred_naive);
    const std::vector<dvec3> model = model_image(naive.gbuffer, s);
    for (Method m : every_method) {
        SCOPED_TRACE(render::method_name(m));
        const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
        EXPECT_EQ(non_finite(f), 0);
        double peak = 0;
        const double err = relative_error(f, model, &peak);
        std::printf("%s: peak %.3g, %.3g of it from the model\n", render::method_name(m).c_str(), peak, err);
        EXPECT_GT(peak, 1e20);
        // 1002 lights: + N 2^-24 for the float sum, as in test_light_count_limits.cpp.
        const double sum = 1002 * std::ldexp(1.0, -24);
        if (m == Method::deferred_naive || m == Method::deferred) {
            EXPECT_LE(err, test_support::lighting_tolerance(s) + sum);
        }
        if (m == Method::forward_phong) {
            EXPECT_LE(err, forward_tolerance + sum);
        }
    }
}

// ---- image sizes: 1 x 1, primes, 16384 wide ------------------------------------------------------
//
// Tiles of 8 x 8 and coarse tiles of 32 x 32 that the image does not fill, and the widest image
// the renderer takes. Every method: finite, the same coverage; the per-pixel methods within their
// tolerance of the model.
// Catches: a dispatch rounded down (the last column or row unshaded), a tile index that wraps.
TEST_F(FailureCases, OnePixelPrimeSizesAndTheWidestImage) {
    struct Size {
        int w, h;
        double fov;
    };
    for (Size size : {Size{1, 1, 10.0}, Size{31, 17, 45.0}, Size{127, 61, 45.0}, Size{16384, 4, 0.02}}) {
        SCOPED_TRACE(std::to_string(size.w) + "x" + std::to_string(size.h));
        scene::Scene input = test_support::small_scene(size.w, size.h);
        input.camera.target = {0.0, 1.0, 0.0};  // the centre sees the sphere
        input.camera.fov_y_deg = size.fov;
        const scene::PreparedScene prepared = scene::prepare(input);
        const scene::Scene& s = prepared.scene();
        const render::Frame naive = render_with(prepared, Method::deferred_naive);
        const std::vector<dvec3> model = model_image(naive.gbuffer, s);
        int covered = 0;
        for (const dvec3& c : model) covered += std::isnan(c.x) ? 0 : 1;
        EXPECT_GT(covered, 0);
        for (Method m : every_method) {
            SCOPED_TRACE(render::method_name(m));
            const render::Frame f = m == Method::deferred_naive ? naive : render_with(prepared, m);
            ASSERT_EQ(f.color.size(), size_t(4) * size.w * size.h);
            EXPECT_EQ(non_finite(f), 0);
            int coverage_mismatch = 0;
            for (size_t i = 0; i < model.size(); ++i)
                coverage_mismatch += (f.color[4 * i + 3] > 0) != !std::isnan(model[i].x);
            EXPECT_EQ(coverage_mismatch, 0);
            if (m == Method::flat || m == Method::gouraud) continue;
            const double err = relative_error(f, model);
            std::printf("%dx%d %s: %d px covered, %.3g of the peak from the model\n", size.w, size.h,
                        render::method_name(m).c_str(), covered, err);
            EXPECT_LE(err, m == Method::forward_phong ? forward_tolerance : test_support::lighting_tolerance(s));
        }
    }
}

// ---- no lights in the forward methods -------------------------------------------------------------
// (DeferredVsModel.SceneWithoutLightsIsAmbientOnly holds the deferred ones.) Catches: a draw
// skipped when there is no light range to draw, leaving the surface black instead of ambient.
TEST_F(FailureCases, NoLightsIsAmbientOnlyInEveryMethod) {
    scene::Scene s = test_support::small_scene(40, 24);
    s.point_lights.clear();
    const dvec3 sphere_ambient = s.shading.alpha * s.objects[1].material.albedo * s.shading.ambient;
    const dvec3 floor_ambient = s.shading.alpha * s.objects[0].material.albedo * s.shading.ambient;
    for (Method m : every_method) {
        SCOPED_TRACE(render::method_name(m));
        const render::Frame f = render_with(scene::prepare(s), m);
        int covered = 0;
        double err = 0;
        for (size_t i = 0; i < f.color.size() / 4; ++i) {
            if (f.color[4 * i + 3] == 0.0f) continue;
            ++covered;
            const dvec3 c = rgb(f, i);
            err = std::max(err, std::min(glm::length(c - sphere_ambient), glm::length(c - floor_ambient)));
        }
        EXPECT_GT(covered, 200);
        EXPECT_LE(err, 3e-7);  // the G-buffer's 16-bit rho: alpha L_indirect 0.5/65535 = 2.4e-7, + rounding
    }
}

// ---- grazing floors: loose tile depth bounds -----------------------------------------------------
//
// A floor seen from 0.4 above it, 2000 lights of range about 3 (cutoff 1e-3). An 8 x 8 tile at
// distance d covers a view angle of 8 px x 0.33 degrees = 0.047 rad, so its surface points spread
// over d^2 / 0.4 x 0.047 in depth: 12 units at d = 10, 4 light ranges (the two depth slices halve
// that). Each light whose sphere touches that box is evaluated at all 64 pixels, most of which it
// does not reach. Seen from above, the same floor's tiles are flat boxes. The tiled method stays
// exact in both (the same lights in the same order as the naive one: bit for bit); only the
// share of evaluations that count, the culling efficiency, drops.
// The tiled method's work predicted on the CPU from the G-buffer: per 8 x 8 tile, the boxes of its
// surface points in CULL_SLICES depth slices (as tile_bounds.comp splits them), and the lights whose
// sphere reaches either box (light_reaches_box); every covered pixel evaluates its tile's list.
// And the pairs within range. Both in double: a light whose sphere touches a box to within float
// rounding may be counted differently, which the 1% allowed below leaves room for.
struct TileWork {
    double evaluated = 0, in_range = 0;
};
TileWork predicted_tile_work(const render::GBufferContents& g, const scene::Scene& prepared) {
    TileWork work;
    const int tiles_x = (g.width + TILE_SIZE - 1) / TILE_SIZE, tiles_y = (g.height + TILE_SIZE - 1) / TILE_SIZE;
    for (int ty = 0; ty < tiles_y; ++ty)
        for (int tx = 0; tx < tiles_x; ++tx) {
            std::vector<dvec3> points;
            for (int y = ty * TILE_SIZE; y < std::min(g.height, (ty + 1) * TILE_SIZE); ++y)
                for (int x = tx * TILE_SIZE; x < std::min(g.width, (tx + 1) * TILE_SIZE); ++x)
                    if (g.position[size_t(y) * g.width + x].w != 0.0f)
                        points.push_back(dvec3(g.position[size_t(y) * g.width + x]));
            if (points.empty()) continue;
            double near = INFINITY, far = -INFINITY;
            for (const dvec3& p : points) {
                near = std::min(near, glm::length(p));
                far = std::max(far, glm::length(p));
            }
            dvec3 lo[CULL_SLICES], hi[CULL_SLICES];
            for (int k = 0; k < CULL_SLICES; ++k) lo[k] = dvec3(INFINITY), hi[k] = dvec3(-INFINITY);
            for (const dvec3& p : points) {
                const int k = int(std::clamp((glm::length(p) - near) * CULL_SLICES / std::max(far - near, 1e-30), 0.0,
                                             CULL_SLICES - 1.0));
                lo[k] = glm::min(lo[k], p);
                hi[k] = glm::max(hi[k], p);
            }
            int listed = 0;
            for (const scene::PointLight& l : prepared.point_lights) {
                const dvec3 c = l.position - g.origin;
                bool reaches = !l.range;
                for (int k = 0; k < CULL_SLICES && !reaches; ++k) {
                    const dvec3 outside = glm::max(glm::max(lo[k] - c, c - hi[k]), dvec3(0.0));
                    reaches = glm::dot(outside, outside) < *l.range * *l.range;
                }
                listed += reaches ? 1 : 0;
                for (const dvec3& p : points) work.in_range += !l.range || glm::length(p - c) < *l.range ? 1 : 0;
            }
            work.evaluated += double(listed) * double(points.size());
        }
    return work;
}

// Catches: a tile box that leaves out points (lights dropped: the images differ).
TEST_F(FailureCases, GrazingFloorLoosensTheTileDepthBounds) {
    const scene::PreparedScene grazing = load("failure_grazing_floor.json");
    scene::PreparedScene top = grazing;
    scene::Camera above = grazing.scene().camera;
    above.position = {0.0, 8.0, -7.5};
    above.target = {0.0, 0.0, -7.5};
    above.up = {0.0, 0.0, -1.0};
    top.set_view(above, grazing.scene().width, grazing.scene().height);
    double efficiency[2] = {0, 0};
    int max_per_tile[2] = {0, 0};
    for (int view : {0, 1}) {
        SCOPED_TRACE(view == 0 ? "grazing" : "from above");
        const scene::PreparedScene& prepared = view == 0 ? grazing : top;
        const scene::Scene& s = prepared.scene();
        const render::Frame tiled = render_with(prepared, Method::deferred),
                            naive = render_with(prepared, Method::deferred_naive);
        EXPECT_EQ(tiled.color, naive.color);
        const test_support::Comparison c = test_support::compare_with_model(tiled, prepared);
        EXPECT_EQ(c.non_finite, 0);
        EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(s) + 2000 * std::ldexp(1.0, -24));
        efficiency[view] = double(tiled.stats.in_range) / double(tiled.stats.evaluated);
        const TileWork predicted = predicted_tile_work(tiled.gbuffer, s);
        std::printf("predicted: %.0f evaluations, %.0f in range; measured %llu, %llu\n", predicted.evaluated,
                    predicted.in_range, (unsigned long long)tiled.stats.evaluated,
                    (unsigned long long)tiled.stats.in_range);
        EXPECT_NEAR(double(tiled.stats.evaluated), predicted.evaluated, 0.01 * predicted.evaluated);
        EXPECT_NEAR(double(tiled.stats.in_range), predicted.in_range, 0.01 * predicted.in_range);
        const double px = double(tiled.stats.covered_pixels);
        std::printf(
            "%s: %.0f px; per pixel %.1f lights in range, %.1f evaluated by the tiles (all lights: %d): "
            "efficiency %.3f; %.1f lights per tile (max %d)\n",
            view == 0 ? "grazing floor" : "floor from above", px, double(tiled.stats.in_range) / px,
            double(tiled.stats.evaluated) / px, tiled.light_count, efficiency[view], tiled.stats.mean_lights_per_tile,
            tiled.stats.max_lights_per_tile);
        EXPECT_GT(px, 5000);
        EXPECT_EQ(tiled.stats.overflow_tiles, 0);
        max_per_tile[view] = tiled.stats.max_lights_per_tile;
    }
    std::printf("efficiency grazing / from above %.2f; most lights in a tile %d against %d\n",
                efficiency[0] / efficiency[1], max_per_tile[0], max_per_tile[1]);
    EXPECT_LT(efficiency[0], efficiency[1]);  // the failure: loose boxes where the floor grazes
    EXPECT_GT(max_per_tile[0], max_per_tile[1]);
}

// ---- temporal stability -----------------------------------------------------------------------------
//
// A camera path of 8 frames (an orbit, 1.5 degrees a frame) over a coarse sphere (12 segments) on a
// floor with 60 lights whose ranges come from the cutoff 0.02. For each method the error against the
// exact image (the analytic scene ray-cast at pixel centres, every light at full reach) is taken per
// frame; its change from one frame to the next is the flicker the method adds to what the exact
// scene does. Pixels count where the rasterised and the exact scene see the same object in both frames.
// Predicted: flat changes most (a facet edge crossing a pixel steps by the facet jump), Gouraud
// next (the highlight crawls between vertices), the per-pixel methods least; the tiled method
// adds no flicker of its own (bit for bit the all-lights image, every frame). The ranges: a hard
// cut at R would step by a light's whole contribution there, up to 1.09 eps (beta rho + gamma rho_s),
// as a point crosses R; the window fades it, so the cutoff's error changes smoothly. Both are
// computed on the CPU from the G-buffer, and the GPU's cutoff error (ranges against none, same
// G-buffer) must be the window's.
// Catches: tiles that flicker (the tiled image leaving the naive one), a range cut without the window.
TEST_F(FailureCases, TemporalStabilityAlongACameraPath) {
    scene::Scene input = test_support::small_scene(64, 40);
    input.objects[1].tessellation = 12;
    scene::LightGenerator g;
    g.count = 60;
    g.seed = 11;
    g.bounds_min = {-4.0, 0.2, -4.0};
    g.bounds_max = {4.0, 2.5, 4.0};
    g.intensity_min = 0.1;
    g.intensity_max = 0.3;
    input.light_generators = {g};
    input.attenuation.cutoff = 0.02;
    scene::PreparedScene prepared = scene::prepare(input);
    const scene::Scene& s = prepared.scene();
    scene::Scene unlimited = s;  // the same lights at full reach
    for (scene::PointLight& l : unlimited.point_lights) l.range.reset();
    unlimited.attenuation.cutoff = 0.0;  // else preparing gives the lights their ranges again
    scene::PreparedScene exact_prepared = scene::prepare(unlimited);
    const scene::Scene& exact = exact_prepared.scene();
    const dvec3 target = s.camera.target, offset = s.camera.position - s.camera.target;

    constexpr int n_frames = 8, n_methods = 5;
    struct Track {
        double max_change = 0, sum_sq = 0;
        long count = 0;
        void add(double change) {
            max_change = std::max(max_change, std::isfinite(change) ? change : INFINITY);
            sum_sq += change * change;
            ++count;
        }
    };
    Track tracks[n_methods], hard_cut, window, gpu_cut;
    std::vector<dvec3> prev[n_methods], prev_hard, prev_window, prev_gpu_cut;
    std::vector<char> prev_valid;
    double peak = 0, cut_mismatch = 0;
    for (int k = 0; k < n_frames; ++k) {
        const double a = k * 1.5 * std::numbers::pi / 180.0;
        const dvec3 position = target + dvec3(std::cos(a) * offset.x + std::sin(a) * offset.z, offset.y,
                                              -std::sin(a) * offset.x + std::cos(a) * offset.z);
        scene::Camera camera = s.camera;
        camera.position = position;
        prepared.set_view(camera, s.width, s.height);
        exact_prepared.set_view(camera, s.width, s.height);
        const std::vector<model::RayHit> hits = model::raycast_scene(exact);
        const std::vector<glm::dvec4> truth = model::shade_exact(exact, hits);
        render::Frame frames[n_methods];
        for (int m = 0; m < n_methods; ++m) frames[m] = render_with(prepared, every_method[m]);
        const render::Frame& naive = frames[3];
        EXPECT_EQ(frames[4].color, naive.color) << "frame " << k;  // no tile flicker
        const render::Frame naive_full = render_with(exact_prepared, Method::deferred_naive);
        const size_t n = truth.size();
        std::vector<char> valid(n);
        std::vector<dvec3> err[n_methods], hard(n), win(n), gpu_c(n);
        for (int m = 0; m < n_methods; ++m) err[m].resize(n);
        for (size_t i = 0; i < n; ++i) {
            valid[i] = hits[i].hit && naive.gbuffer.position[i].w > 0.0f &&
                       glm::length(dvec3(naive.gbuffer.albedo[i]) - hits[i].surface.albedo) < 1.0 / 255.0;
            if (!valid[i]) continue;
            peak = std::max(peak, luminance(dvec3(truth[i])));
            for (int m = 0; m < n_methods; ++m) err[m][i] = rgb(frames[m], i) - dvec3(truth[i]);
            // The cutoff's error at this G-buffer point: what the lights lose beyond R (hard cut) or
            // to 1 - w(r) (the window), from the model's own terms.
            const glm::vec4 nn = naive.gbuffer.normal[i];
            const model::Surface surf{naive.gbuffer.world_position(i), dvec3(nn), dvec3(naive.gbuffer.albedo[i]),
                                      dvec3(naive.gbuffer.specular[i]), double(nn.w)};
            const dvec3 nrm = glm::normalize(surf.normal), v = glm::normalize(s.camera.position - surf.position);
            for (const scene::PointLight& l : s.point_lights) {
                const dvec3 to_light = l.position - surf.position;
                const double r = glm::length(to_light);
                const dvec3 c =
                    model::direct(surf, nrm, v, to_light / r, model::attenuation(s.attenuation, r) * l.color, s.shading);
                if (l.range && r >= *l.range) hard[i] -= c;
                win[i] -= (1.0 - model::range_window(r, l.range)) * c;
            }
            gpu_c[i] = rgb(naive, i) - rgb(naive_full, i);
            cut_mismatch = std::max(cut_mismatch, glm::length(gpu_c[i] - win[i]));
        }
        if (k > 0) {
            for (size_t i = 0; i < n; ++i) {
                if (!valid[i] || !prev_valid[i]) continue;
                for (int m = 0; m < n_methods; ++m) tracks[m].add(std::abs(luminance(err[m][i] - prev[m][i])));
                hard_cut.add(std::abs(luminance(hard[i] - prev_hard[i])));
                window.add(std::abs(luminance(win[i] - prev_window[i])));
                gpu_cut.add(std::abs(luminance(gpu_c[i] - prev_gpu_cut[i])));
            }
        }
        for (int m = 0; m < n_methods; ++m) prev[m] = std::move(err[m]);
        prev_hard = std::move(hard);
        prev_window = std::move(win);
        prev_gpu_cut = std::move(gpu_c);
        prev_valid = std::move(valid);
    }
    const auto print = [&](const std::string& name, const Track& t) {
        std::printf("%-32s frame-to-frame change beyond the exact image: max %.3g, rms %.3g of the peak (%ld px-frames)\n",
                    name.c_str(), t.max_change / peak, std::sqrt(t.sum_sq / double(t.count)) / peak, t.count);
    };
    for (int m = 0; m < n_methods; ++m) print(render::method_name(every_method[m]), tracks[m]);
    print("cutoff error, hard cut (CPU)", hard_cut);
    print("cutoff error, window (CPU)", window);
    print("cutoff error, window (GPU)", gpu_cut);
    std::printf("GPU cutoff error against the window's, max %.3g of the peak\n", cut_mismatch / peak);
    EXPECT_GT(tracks[0].count, 1500);
    EXPECT_GT(tracks[0].max_change, tracks[1].max_change);                          // flat > Gouraud
    for (int m : {2, 3, 4}) EXPECT_GT(tracks[1].max_change, tracks[m].max_change);  // Gouraud > per pixel
    EXPECT_LE(cut_mismatch / peak, 4 * test_support::lighting_tolerance(s));
    EXPECT_GT(hard_cut.max_change, 2.0 * window.max_change);  // the window removes the pop
}

// deferred-tree on a smooth floor under 1500 coloured lights at full reach, along a 30-frame
// camera path (an orbit, 1 degree a frame, about a pixel), against the exact image (deferred-naive)
// in the PNG's tone map (exposed as the bench exposes: the exact image's geometric mean luminance
// to 0.18): at the default E (0.05) no step at a tile border differs from the exact image's by
// more than 1/255, and no pixel where the exact image is stable changes by more than 1/255 beyond
// it. E = 1.0 is measured alongside (docs/failure-cases.md).
// Catches: a cut that changes from tile to tile or from frame to frame by more than 8 bits show.
TEST_F(FailureCases, LightTreeLeavesNoSeamsOrFlickerAt8Bits) {
    scene::Scene input = test_support::small_scene(96, 64);
    input.objects.resize(1);  // the floor alone
    input.objects[0].size = 16.0;
    input.camera.position = {0.0, 5.0, 8.0};
    input.camera.target = {0.0, 0.0, 0.0};
    input.point_lights.clear();
    input.light_generators = {{.count = 1500,
                               .seed = 5,
                               .bounds_min = {-8.0, 0.3, -8.0},
                               .bounds_max = {8.0, 2.5, 8.0},
                               .intensity_min = 0.05,
                               .intensity_max = 0.1}};
    input.attenuation.cutoff = 0.0;
    const dvec3 target = input.camera.target, offset = input.camera.position - input.camera.target;
    const auto pixels = [](const std::vector<float>& rgba) {
        std::vector<glm::dvec4> out(rgba.size() / 4);
        for (size_t i = 0; i < out.size(); ++i)
            out[i] = glm::dvec4(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]);
        return out;
    };
    input.tree_min_lights = 0;  // the cut, which every light would otherwise replace at 1500 lights
    for (const double error : {0.05, 1.0}) {
        input.tree_error = error;
        scene::PreparedScene prepared = scene::prepare(input);
        const scene::Scene& s = prepared.scene();
        double exposure = 0, seam_max = 0, flicker_max = 0;
        long seams = 0, pairs = 0, flickering = 0, stable = 0;
        std::vector<float> previous;
        std::vector<glm::dvec4> previous_exact;
        for (int k = 0; k < 30; ++k) {
            const double a = k * std::numbers::pi / 180.0;
            scene::Camera camera = s.camera;
            camera.position = target + dvec3(std::cos(a) * offset.x + std::sin(a) * offset.z, offset.y,
                                             -std::sin(a) * offset.x + std::cos(a) * offset.z);
            prepared.set_view(camera, s.width, s.height);
            const render::Frame tree = render_with(prepared, Method::deferred_tree);
            const std::vector<glm::dvec4> exact = pixels(render_with(prepared, Method::deferred_naive).color);
            if (k == 0) {
                double log_sum = 0;
                int covered = 0;
                for (const glm::dvec4& e : exact)
                    if (e.a > 0) log_sum += std::log(std::max(luminance(dvec3(e)), 1e-9)), ++covered;
                ASSERT_GT(covered, s.width * s.height / 2);
                exposure = 0.18 / std::exp(log_sum / covered);
            }
            const bench::TileSeams t = bench::tile_seams(tree.color, exact, s.width, s.height, TILE_SIZE, exposure);
            seams += t.above, pairs += t.pairs, seam_max = std::max(seam_max, t.max_excess_255);
            if (k > 0) {
                const bench::Flicker f = bench::flicker(previous, previous_exact, tree.color, exact, exposure);
                flickering += f.flickering, stable += f.stable, flicker_max = std::max(flicker_max, f.max_excess_255);
            }
            previous = tree.color;
            previous_exact = exact;
        }
        std::printf(
            "deferred-tree E %.2f, 30 frames: tile-border pairs above 1/255 beyond the exact image's step "
            "%ld of %ld (largest %.3f/255); pixels flickering beyond it %ld of %ld stable (largest %.3f/255)\n",
            error, seams, pairs, seam_max, flickering, stable, flicker_max);
        EXPECT_GT(stable, 29L * s.width * s.height / 4) << "most of the floor is stable from frame to frame";
        if (error == 0.05) {
            EXPECT_EQ(seams, 0) << "largest " << seam_max << "/255";
            EXPECT_EQ(flickering, 0) << "largest " << flicker_max << "/255";
        }
    }
}

}  // namespace

namespace {

// Catches: world_mesh normalising a zero vertex normal into NaN (glm::normalize of a zero vector is
// 0/0). The model and the shaders read a zero normal as "no direction: ambient only"
// (docs/model.md), and the GPU got NaN instead, kept off the image only by the IEEE comparison in
// usable_normal (Vulkan lets an implementation not preserve NaN, where that would not hold).
TEST(FailureCasesMesh, ZeroVertexNormalsStayZeroInWorldSpace) {
    auto mesh = std::make_shared<scene::TriangleMesh>();
    mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
    mesh->normals = {{0, 0, 0}, {0, 2, 0}, {0, 1, 0}};
    mesh->indices = {0, 1, 2};
    scene::Object o;
    o.kind = scene::MeshKind::triangles;
    o.mesh = mesh;
    o.rotation_deg = {10.0, 20.0, 30.0};
    o.scale = {1.0, 3.0, 0.5};
    const scene::Mesh world = scene::world_mesh(o);
    ASSERT_EQ(world.normals.size(), 3u);
    EXPECT_EQ(world.normals[0], dvec3(0.0));
    for (int v : {1, 2}) {
        EXPECT_TRUE(std::isfinite(world.normals[v].x) && std::isfinite(world.normals[v].y) &&
                    std::isfinite(world.normals[v].z));
        EXPECT_NEAR(glm::length(world.normals[v]), 1.0, 1e-12);
    }
}

}  // namespace
