// High shininess: s^m near its peak, per pixel against the CPU double model on the same surface
// points, for every GPU path that shades per pixel (both lighting methods and per-fragment Phong).
// The camera zooms in so that the highlight covers many pixels: there s is within 1/m of 1, where
// evaluating s^m from a rounded cosine loses most of float's digits (docs/model.md, "Precision of
// the GPU path").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "render/reference_shading.h"
#include "scene/lights.h"

namespace {

using test_support::gpu;

class HighlightPrecision : public test_support::GpuTest {};

// s^m = exp(-m (1 - s)) approximately, and 1 - s = theta^2 / 2 for the angle theta between r and v
// (Phong) or n and h (Blinn-Phong, whose angle is half as large): the highlight falls to e^-4 at
// theta = 2 sqrt(2/m). Its half-width in the angle between r and v, for either form.
double highlight_half_angle(double m, scene::SpecularModel specular) {
    return (specular == scene::SpecularModel::blinn_phong ? 4.0 : 2.0) * std::sqrt(2.0 / m);
}

// A reflectance that the G-buffer's 16-bit unorm holds exactly: forward Phong shades with the
// material's float value, the model with the G-buffer's, and these must be the same number.
double unorm16_exact(double value) { return double(float(std::round(value * 65535.0)) / 65535.0f); }

scene::Object with_material(scene::Object o, double albedo, double m) {
    o.material = {glm::dvec3(unorm16_exact(albedo)), {1.0, 1.0, 1.0}, m};
    return o;
}

// A floor seen at 1.7 degrees, with the light as low beyond its far edge: the mirror direction
// meets the camera at grazing incidence (n.l = 0.03). The floor ends before the light, and its
// diffuse reflectance is low, so that the highlight is the peak of the image. The highlight is a
// streak there, and the field of view fits its narrow side. Phong's r and v part about as fast as
// the view direction turns, but the streak ends at the floor's far edge, 0.6 degrees above the
// mirror point: no more than 3 degrees. Blinn-Phong's streak is narrow across: turning the view
// sideways by phi tilts h by phi / sin(1.7 degrees).
scene::Scene grazing_floor(double m, scene::SpecularModel specular) {
    scene::Scene s = test_support::small_scene(96, 64);
    scene::Object floor = s.objects[0];
    floor.size = 20.0;
    s.objects = {with_material(floor, 0.1, m)};
    s.shading.specular = specular;
    s.shading.ambient = glm::dvec3(0.0);
    s.camera.position = {0.0, 0.3, 5.0};
    s.camera.target = {0.0, 0.0, -5.0};
    const double aspect = double(s.width) / s.height, sin_elevation = 0.03;
    const double fov_rad = specular == scene::SpecularModel::phong
                               ? std::min(3.0 * std::numbers::pi / 180.0, 2.0 * highlight_half_angle(m, specular))
                               : 2.0 * sin_elevation * highlight_half_angle(m, specular) / aspect;
    s.camera.fov_y_deg = fov_rad * 180.0 / std::numbers::pi;
    s.point_lights = {{{0.0, 0.3, -15.0}, {100.0, 100.0, 100.0}, std::nullopt}};
    return s;
}

// The highlight on a unit sphere, 3 units away: the normal turns by 3 radians per radian of view
// angle, r twice as fast, so the highlight's view angle is a sixth of its angle between r and v.
scene::Scene zoomed_sphere(double m, scene::SpecularModel specular) {
    scene::Scene s = test_support::small_scene(96, 64);
    scene::Object sphere = s.objects[1];
    sphere.tessellation = 64;
    s.objects = {with_material(sphere, 0.5, m)};
    s.shading.specular = specular;
    s.shading.ambient = glm::dvec3(0.0);
    const glm::dvec3 centre = sphere.translation, light(2.0, 3.0, 3.0);
    s.camera.position = {0.0, 1.5, 4.0};
    // The point whose normal halves the directions to light and camera (from the centre: close
    // enough to put the highlight in view).
    s.camera.target = centre + glm::normalize(glm::normalize(light - centre) + glm::normalize(s.camera.position - centre));
    s.camera.near_plane = 1.0;
    s.camera.fov_y_deg = 2.0 * highlight_half_angle(m, specular) / 6.0 * 180.0 / std::numbers::pi;
    s.point_lights = {{light, {10.0, 10.0, 10.0}, std::nullopt}};
    return s;
}

// Every per-pixel GPU path against the model on the deferred G-buffer. Forward Phong rasterises
// the same triangles with the same interpolation, so the G-buffer holds its surface points too.
void expect_highlight_matches_model(const scene::Scene& input) {
    const scene::PreparedScene prepared = scene::prepare(input);
    const scene::Scene& s = prepared.scene();
    const double tolerance = test_support::lighting_tolerance(s);
    const render::Frame naive = gpu().renderer->render(prepared, {render::Method::deferred_naive});
    const std::vector<glm::dvec4> reference = render::shade_reference(naive.gbuffer, s);
    double peak = 0.0;
    for (const glm::dvec4& p : reference) peak = std::max({peak, p.r, p.g, p.b});
    int highlight_pixels = 0;  // where s^m > 1/2, roughly: the highlight is resolved
    for (const glm::dvec4& p : reference) highlight_pixels += std::max({p.r, p.g, p.b}) > 0.5 * peak ? 1 : 0;
    EXPECT_GT(highlight_pixels, 20);
    for (render::Method method :
         {render::Method::deferred_naive, render::Method::deferred, render::Method::forward_phong}) {
        SCOPED_TRACE(render::method_name(method));
        const render::Frame frame =
            method == render::Method::deferred_naive ? naive : gpu().renderer->render(prepared, {method});
        const test_support::Comparison c = test_support::compare_with_reference(frame.color, reference);
        std::printf("m %g %s %s: relative %.3g (tolerance %.3g), %d px above half the peak\n",
                    s.objects[0].material.shininess,
                    s.shading.specular == scene::SpecularModel::phong ? "phong" : "blinn-phong",
                    render::method_name(method).c_str(), c.max_relative_error, tolerance, highlight_pixels);
        EXPECT_EQ(c.non_finite, 0);
        EXPECT_EQ(c.coverage_mismatches, 0);
        EXPECT_GT(c.covered_pixels, 0);
        EXPECT_LE(c.max_relative_error, tolerance);
    }
}

constexpr double shininesses[] = {256.0, 2000.0, 10000.0};
constexpr scene::SpecularModel forms[] = {scene::SpecularModel::phong, scene::SpecularModel::blinn_phong};

TEST_F(HighlightPrecision, GrazingFloor) {
    for (scene::SpecularModel form : forms)
        for (double m : shininesses) {
            SCOPED_TRACE(m);
            expect_highlight_matches_model(grazing_floor(m, form));
        }
}

TEST_F(HighlightPrecision, ZoomedSphere) {
    for (scene::SpecularModel form : forms)
        for (double m : shininesses) {
            SCOPED_TRACE(m);
            expect_highlight_matches_model(zoomed_sphere(m, form));
        }
}

// The edge conventions of the power: s^0 = 1 for every s >= 0 (a uniform term), 0 < m < 1 finite
// where s -> 0 at the edge of the lit side; no NaN or Inf anywhere.
TEST_F(HighlightPrecision, SmallExponents) {
    for (scene::SpecularModel form : forms)
        for (double m : {0.0, 0.25, 1.0}) {
            SCOPED_TRACE(m);
            scene::Scene s = test_support::small_scene();
            s.shading.specular = form;
            for (scene::Object& o : s.objects) o = with_material(o, 0.5, m);
            s.point_lights.push_back({{-3.0, 0.5, -1.0}, {2.0, 2.0, 2.0}, std::nullopt});  // grazing the floor
            expect_highlight_matches_model(s);
        }
}

}  // namespace
