// The CPU model against the lecture's worked examples and the edge conventions of docs/model.md.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "model/phong.h"

namespace {

using glm::dvec3;
constexpr double inv_pi = 1.0 / std::numbers::pi;

void expect_near(dvec3 actual, dvec3 expected, double tol = 1e-12) {
    EXPECT_NEAR(actual.x, expected.x, tol);
    EXPECT_NEAR(actual.y, expected.y, tol);
    EXPECT_NEAR(actual.z, expected.z, tol);
}

// A surface at the origin facing +y, camera straight above: the lecture's basic setting.
model::Surface flat_surface(dvec3 albedo, double shininess = 32.0) {
    return {dvec3(0.0), dvec3(0, 1, 0), albedo, dvec3(1.0), shininess};
}

scene::Scene one_light_scene(dvec3 light_position, dvec3 light_color) {
    scene::Scene s;
    s.camera.position = dvec3(0, 5, 0);
    s.attenuation.model = scene::AttenuationModel::none;
    s.point_lights.push_back({light_position, light_color, std::nullopt});
    return s;
}

TEST(Model, YellowSurfaceReflectsYellowUnderWhiteLight) {
    scene::Scene s = one_light_scene(dvec3(0, 1, 0), dvec3(1.0));
    s.shading.gamma = 0.0;  // the lecture's diffuse example has no highlight
    expect_near(model::shade(flat_surface(dvec3(1, 1, 0)), s), inv_pi * dvec3(1, 1, 0));
}

TEST(Model, YellowSurfaceReflectsRedUnderRedLight) {
    scene::Scene s = one_light_scene(dvec3(0, 1, 0), dvec3(1, 0, 0));
    s.shading.gamma = 0.0;
    expect_near(model::shade(flat_surface(dvec3(1, 1, 0)), s), inv_pi * dvec3(1, 0, 0));
}

TEST(Model, YellowSurfaceIsBlackUnderBlueLight) {
    scene::Scene s = one_light_scene(dvec3(0, 1, 0), dvec3(0, 0, 1));
    s.shading.gamma = 0.0;
    expect_near(model::shade(flat_surface(dvec3(1, 1, 0)), s), dvec3(0.0));
}

TEST(Model, LambertCosineLaw) {
    // Light at 60 degrees from the normal: half the illumination of head-on light.
    scene::Scene s = one_light_scene(dvec3(std::sin(std::numbers::pi / 3), std::cos(std::numbers::pi / 3), 0), dvec3(1.0));
    s.shading.gamma = 0.0;
    expect_near(model::shade(flat_surface(dvec3(1.0)), s), 0.5 * inv_pi * dvec3(1.0));
}

TEST(Model, RedCubeInYellowRoomAmbient) {
    scene::Scene s;
    s.shading.ambient = dvec3(1, 1, 0);  // L_indirect from the yellow walls, no direct light
    expect_near(model::shade(flat_surface(dvec3(1, 0, 0)), s), dvec3(inv_pi, 0, 0));
}

TEST(Model, ReflectionVector) {
    const dvec3 n(0, 1, 0), l = glm::normalize(dvec3(1, 1, 0));
    const dvec3 r = model::reflection(l, n);
    expect_near(r, glm::normalize(dvec3(-1, 1, 0)));
    EXPECT_NEAR(glm::length(r), 1.0, 1e-15);             // r is normalised when l and n are
    EXPECT_NEAR(glm::dot(r, n), glm::dot(l, n), 1e-15);  // equal angles on both sides
}

TEST(Model, BlinnHalfVector) {
    const dvec3 l = glm::normalize(dvec3(1, 1, 0)), v = glm::normalize(dvec3(-1, 1, 0));
    expect_near(*model::half_vector(l, v), dvec3(0, 1, 0));
    EXPECT_FALSE(model::half_vector(dvec3(1, 0, 0), dvec3(-1, 0, 0)).has_value());  // l + v = 0
}

TEST(Model, PhongHighlightMaximalWhereViewerMeetsReflection) {
    // Light and camera mirrored about the normal: s = 1, so L = L_i (n.l) (beta rho + gamma rho_s).
    scene::Scene s = one_light_scene(dvec3(1, 1, 0), dvec3(1.0));
    s.camera.position = dvec3(-1, 1, 0);
    const double n_dot_l = 1.0 / std::sqrt(2.0);
    const dvec3 red(1, 0, 0);
    expect_near(model::shade(flat_surface(red, 100.0), s), n_dot_l * (inv_pi * red + dvec3(1.0)));
    s.shading.specular = scene::SpecularModel::blinn_phong;  // h = n here too
    expect_near(model::shade(flat_surface(red, 100.0), s), n_dot_l * (inv_pi * red + dvec3(1.0)));
}

TEST(Model, HighlightHasLightColourNotSurfaceColour) {
    scene::Scene s = one_light_scene(dvec3(1, 1, 0), dvec3(1.0));
    s.camera.position = dvec3(-1, 1, 0);
    s.shading.beta = 0.0;
    const dvec3 result = model::shade(flat_surface(dvec3(1, 0, 0), 50.0), s);
    EXPECT_NEAR(result.x, result.y, 1e-15);
    EXPECT_NEAR(result.y, result.z, 1e-15);
}

TEST(Model, PhongAndBlinnDifferOffTheMirrorDirection) {
    scene::Scene s = one_light_scene(dvec3(1, 1, 0), dvec3(1.0));
    s.camera.position = dvec3(-1, 2, 0.5);
    s.shading.beta = 0.0;
    const model::Surface surf = flat_surface(dvec3(0.5), 10.0);
    const dvec3 l = glm::normalize(dvec3(1, 1, 0)), v = glm::normalize(s.camera.position);
    const double phong = std::pow(glm::dot(model::reflection(l, surf.normal), v), 10.0);
    const double blinn = std::pow(glm::dot(surf.normal, glm::normalize(l + v)), 10.0);
    expect_near(model::shade(surf, s), dvec3(l.y * phong));
    s.shading.specular = scene::SpecularModel::blinn_phong;
    expect_near(model::shade(surf, s), dvec3(l.y * blinn));
}

TEST(Model, AttenuationForms) {
    scene::Attenuation att;
    att.model = scene::AttenuationModel::none;
    EXPECT_EQ(model::attenuation(att, 7.0), 1.0);
    att.model = scene::AttenuationModel::inverse_square;
    EXPECT_DOUBLE_EQ(model::attenuation(att, 2.0), 0.25);
    att.model = scene::AttenuationModel::polynomial;
    att.kc = 1.0, att.kl = 0.5, att.kq = 0.25;
    EXPECT_DOUBLE_EQ(model::attenuation(att, 2.0), 1.0 / 3.0);
}

TEST(Model, InverseSquareIsFiniteAtZeroDistance) {
    scene::Attenuation att;
    att.model = scene::AttenuationModel::inverse_square;
    const double cap = 1.0 / (model::min_light_distance * model::min_light_distance);
    EXPECT_DOUBLE_EQ(model::attenuation(att, 0.0), cap);
    EXPECT_DOUBLE_EQ(model::attenuation(att, 1e-9), cap);
    // A light on the surface point lights it head-on at the capped distance: finite, documented.
    scene::Scene s = one_light_scene(dvec3(0.0), dvec3(1.0));
    s.attenuation.model = scene::AttenuationModel::inverse_square;
    const dvec3 result = model::shade(flat_surface(dvec3(1.0), 8.0), s);
    EXPECT_TRUE(std::isfinite(result.x) && std::isfinite(result.y) && std::isfinite(result.z));
    expect_near(result, cap * dvec3(inv_pi + 1.0), 1e-4);  // l = n = v: full diffuse and specular
}

TEST(Model, RangeWindowIsOneInsideFallsToZeroAtRange) {
    EXPECT_EQ(model::range_window(100.0, std::nullopt), 1.0);
    EXPECT_EQ(model::range_window(0.0, 5.0), 1.0);
    EXPECT_EQ(model::range_window(5.0, 5.0), 0.0);
    EXPECT_EQ(model::range_window(6.0, 5.0), 0.0);
    EXPECT_NEAR(model::range_window(2.5, 5.0), std::pow(1.0 - 1.0 / 16.0, 2), 1e-15);
}

TEST(Model, FogAtStartBetweenEndAndBeyond) {
    scene::Fog fog;
    fog.enabled = true;
    fog.start = 10.0, fog.end = 20.0;
    EXPECT_EQ(model::fog_visibility(fog, 5.0), 1.0);
    EXPECT_EQ(model::fog_visibility(fog, 10.0), 1.0);
    EXPECT_DOUBLE_EQ(model::fog_visibility(fog, 15.0), 0.5);
    EXPECT_EQ(model::fog_visibility(fog, 20.0), 0.0);
    EXPECT_EQ(model::fog_visibility(fog, 30.0), 0.0);
    fog.end = fog.start;  // degenerate: a hard step at d_start
    EXPECT_EQ(model::fog_visibility(fog, 9.999), 1.0);
    EXPECT_EQ(model::fog_visibility(fog, 10.0), 0.0);
    fog.enabled = false;
    EXPECT_EQ(model::fog_visibility(fog, 1e9), 1.0);
}

TEST(Model, FogBlendsTowardsFogColour) {
    scene::Scene s;
    s.shading.ambient = dvec3(1.0);
    s.camera.position = dvec3(0, 15, 0);
    s.fog = {true, 10.0, 20.0, dvec3(0.2, 0.4, 0.6)};
    const model::Surface surf = flat_surface(dvec3(1.0));
    expect_near(model::shade(surf, s), 0.5 * dvec3(inv_pi) + 0.5 * s.fog.color);
    EXPECT_EQ(model::empty_pixel(s), s.fog.color);
}

TEST(Model, ShininessZeroIsUniformNeverNaN) {
    // x^0 = 1 for every x >= 0: the specular term is gamma rho_s wherever n.l > 0, even where s = 0.
    EXPECT_EQ(model::power(0.0, 0.0), 1.0);
    EXPECT_EQ(model::power(0.3, 0.0), 1.0);
    EXPECT_EQ(model::power(0.0, 2.0), 0.0);
    EXPECT_EQ(model::power(-0.5, 3.0), 0.0);  // never pow of a negative
    scene::Scene s = one_light_scene(dvec3(0, 1, 0), dvec3(1.0));
    s.camera.position = dvec3(5, 0.0001, 0);  // grazing view: r.v is about 0
    s.shading.beta = 0.0;
    expect_near(model::shade(flat_surface(dvec3(1.0), 0.0), s), dvec3(1.0));
}

TEST(Model, LightBehindSurfaceGivesNothing) {
    scene::Scene s = one_light_scene(dvec3(0, -1, 0), dvec3(1.0));
    s.camera.position = dvec3(0, -5, 0);  // even a viewer on the light's side sees no highlight
    expect_near(model::shade(flat_surface(dvec3(1.0), 0.0), s), dvec3(0.0));
    scene::Scene d;
    d.directional_lights.push_back({dvec3(0, 1, 0), dvec3(1.0)});  // travelling upwards, from below
    expect_near(model::shade(flat_surface(dvec3(1.0)), d), dvec3(0.0));
}

TEST(Model, DirectionalLightHasNoAttenuation) {
    scene::Scene s;
    s.camera.position = dvec3(0, 5, 0);
    s.shading.gamma = 0.0;
    s.directional_lights.push_back({dvec3(0, -1, 0), dvec3(2.0)});
    expect_near(model::shade(flat_surface(dvec3(0.5)), s), 2.0 * 0.5 * inv_pi * dvec3(1.0));
}

TEST(Model, ZeroNormalGetsAmbientOnly) {
    scene::Scene s = one_light_scene(dvec3(0, 1, 0), dvec3(1.0));
    s.shading.ambient = dvec3(1.0);
    model::Surface surf = flat_surface(dvec3(1.0));
    surf.normal = dvec3(0.0);
    expect_near(model::shade(surf, s), dvec3(inv_pi));
}

}  // namespace
