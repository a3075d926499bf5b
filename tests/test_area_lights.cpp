// Area lights as numerous point lights: their sampling, the emitter normals' encoding, the exact
// integral they converge to (model/area_light.h) and the GPU's oriented point lights against the
// CPU model, per pixel.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "model/area_light.h"
#include "render/renderer.h"
#include "scene/area_lights.h"
#include "scene/prepared_scene.h"

namespace {

using glm::dvec3;
constexpr double pi = std::numbers::pi;

scene::AreaLight quad_light(int samples, std::uint64_t seed = 1) {
    scene::AreaLight a;
    a.shape = scene::AreaShape::quad;
    a.center = {0.3, 2.6, -0.2};
    a.u = {1.2, 0.0, 0.0};
    a.v = {0.0, -0.2, 0.8};  // faces down: u x v = (0, -0.96, -0.24)
    a.normal = glm::normalize(glm::cross(a.u, a.v));
    a.radiance = {2.0, 1.5, 1.0};
    a.samples = samples;
    a.seed = seed;
    return a;
}

scene::AreaLight disc_light(int samples) {
    scene::AreaLight a;
    a.shape = scene::AreaShape::disc;
    a.center = {-1.5, 1.2, 0.8};
    a.normal = glm::normalize(dvec3(0.6, -0.7, -0.2));
    a.radius = 0.4;
    a.radiance = {1.0, 2.0, 3.0};
    a.samples = samples;
    return a;
}

scene::AreaLight sphere_light(int samples) {
    scene::AreaLight a;
    a.shape = scene::AreaShape::sphere;
    a.center = {1.6, 0.7, 1.4};
    a.radius = 0.25;
    a.radiance = {3.0, 3.0, 2.0};
    a.samples = samples;
    return a;
}

double angle_between(dvec3 a, dvec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

TEST(AreaLights, NormalCodesHoldEveryDirectionWithinAHundredthOfADegree) {
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        // Directions over the whole sphere, the poles and the folds of the octahedron included.
        const double z = 1.0 - 2.0 * (i + 0.5) / 20000.0, phi = i * 2.399963229728653;
        const dvec3 n(std::sqrt(1.0 - z * z) * std::cos(phi), std::sqrt(1.0 - z * z) * std::sin(phi), z);
        const std::uint32_t code = scene::normal_code(n);
        ASSERT_LT(code, scene::normal_code_steps * scene::normal_code_steps);
        const dvec3 back = scene::decode_normal(code);
        EXPECT_NEAR(glm::length(back), 1.0, 1e-15);
        worst = std::max(worst, angle_between(n, back));
        // Codes on the octahedron's folded edges name a direction twice; either decodes to it.
        EXPECT_LT(angle_between(scene::quantized_normal(back), back), 1e-12) << "quantising twice changes nothing";
    }
    for (dvec3 n : {dvec3(0, 0, 1), dvec3(0, 0, -1), dvec3(1, 0, 0), dvec3(-1, 0, 0), dvec3(0, -1, 0)})
        worst = std::max(worst, angle_between(n, scene::quantized_normal(n)));
    std::printf("largest quantisation angle: %.4f degrees\n", worst * 180.0 / pi);
    EXPECT_LT(worst, 0.008 * pi / 180.0);
}

TEST(AreaLights, SamplesAreOneInEachCellOfEqualAreaAndCarryTheEmittersPower) {
    for (int n : {1, 2, 7, 64, 1000}) {
        const scene::AreaLight a = quad_light(n, 5);
        const std::vector<scene::PointLight> lights = scene::sample_area_light(a);
        ASSERT_EQ(lights.size(), size_t(n));
        dvec3 power(0.0);
        const dvec3 corner = a.center - 0.5 * a.u - 0.5 * a.v;
        // Row j of round(sqrt(n)) holds samples floor(j n / rows) .. : each in its own cell.
        const int rows = std::max(1, int(std::lround(std::sqrt(double(n)))));
        size_t k = 0;
        for (int j = 0; j < rows; ++j) {
            const int first = j * n / rows, last = (j + 1) * n / rows;
            for (int i = 0; i < last - first; ++i, ++k) {
                const dvec3 d = lights[k].position - corner;
                // u and v are orthogonal here, so the coordinates are the projections.
                const double s = glm::dot(d, a.u) / glm::dot(a.u, a.u), t = glm::dot(d, a.v) / glm::dot(a.v, a.v);
                EXPECT_GE(s, double(i) / (last - first) - 1e-12);
                EXPECT_LE(s, double(i + 1) / (last - first) + 1e-12);
                EXPECT_GE(t, double(first) / n - 1e-12);
                EXPECT_LE(t, double(last) / n + 1e-12);
                EXPECT_NEAR(glm::dot(d, glm::normalize(glm::cross(a.u, a.v))), 0.0, 1e-12) << "on the quad's plane";
                ASSERT_TRUE(lights[k].normal.has_value());
                EXPECT_LT(angle_between(*lights[k].normal, a.normal), 0.008 * pi / 180.0);
                EXPECT_TRUE(lights[k].generated);
                power += lights[k].color;
            }
        }
        const dvec3 expected = a.radiance * scene::area_of(a);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(power[ch], expected[ch], 1e-12 * expected[ch]) << n << " samples";
        // The same seed gives the same lights; another seed others.
        const auto again = scene::sample_area_light(a), other = scene::sample_area_light(quad_light(n, 6));
        for (size_t i = 0; i < lights.size(); ++i) {
            EXPECT_EQ(again[i].position, lights[i].position);
            EXPECT_NE(other[i].position, lights[i].position);
        }
    }
    for (const scene::AreaLight& a : {disc_light(300), sphere_light(300)}) {
        for (const scene::PointLight& l : scene::sample_area_light(a)) {
            const dvec3 d = l.position - a.center;
            if (a.shape == scene::AreaShape::disc) {
                EXPECT_LE(glm::length(d), a.radius * (1.0 + 1e-12));
                EXPECT_NEAR(glm::dot(d, a.normal), 0.0, 1e-12);
                EXPECT_LT(angle_between(*l.normal, a.normal), 0.008 * pi / 180.0);
            } else {
                EXPECT_NEAR(glm::length(d), a.radius, 1e-12);
                EXPECT_LT(angle_between(*l.normal, d), 0.008 * pi / 180.0) << "a sphere's samples face outwards";
            }
        }
    }
}

scene::Scene diffuse_scene() {
    scene::Scene s;
    s.shading.gamma = 0.0;
    return s;
}

model::Surface floor_point(dvec3 p, dvec3 n = {0.0, 1.0, 0.0}) { return {p, n, {0.5, 0.6, 0.7}, {0.0, 0.0, 0.0}, 1.0}; }

TEST(AreaLights, TheIntegralMatchesClosedForms) {
    const scene::Scene s = diffuse_scene();
    const double beta = s.shading.beta;
    // A disc facing a point on its axis at height h: E = pi L R^2 / (R^2 + h^2).
    scene::AreaLight disc = disc_light(1);
    disc.center = {0.0, 1.5, 0.0};
    disc.normal = {0.0, -1.0, 0.0};
    const model::Surface p = floor_point({0.0, 0.0, 0.0});
    const model::Estimate on_axis = model::area_light_radiance(p, disc, s, 1e-9);
    const double e_disc = pi * 0.16 / (0.16 + 2.25);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(on_axis.value[ch], beta * p.albedo[ch] * disc.radiance[ch] * e_disc, 1e-8);
    // A sphere wholly above the horizon: E = pi L (R / d)^2 cos(theta), the centre's cosine.
    scene::AreaLight sphere = sphere_light(1);
    sphere.center = {0.8, 2.0, -0.5};
    const model::Estimate ball = model::area_light_radiance(p, sphere, s, 1e-9);
    const double d = glm::length(sphere.center), e_ball = pi * std::pow(sphere.radius / d, 2) * sphere.center.y / d;
    std::printf("sphere: cubature %.10f, formula %.10f, estimated error %.2e, %ld evaluations\n", ball.value.x,
                beta * p.albedo.x * sphere.radiance.x * e_ball, ball.error.x, ball.evaluations);
    // The sphere's terminator is a kink the cubature refines until its budget: its own estimate
    // must cover what it misses.
    for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(ball.value[ch], beta * p.albedo[ch] * sphere.radiance[ch] * e_ball, ball.error[ch]);
        EXPECT_LT(ball.error[ch], 1e-3 * ball.value[ch]);
    }
    // Lambert's formula for a quad against the cubature of the same integral (a disc-free quad
    // under polynomial attenuation 1/r^2 takes the cubature's path), above the horizon, across
    // it, behind the quad.
    scene::Scene cubed = s;
    cubed.attenuation.model = scene::AttenuationModel::polynomial;
    cubed.attenuation.kc = 1e-300, cubed.attenuation.kl = 0.0, cubed.attenuation.kq = 1.0;
    const scene::AreaLight quad = quad_light(1);
    int compared = 0;
    for (const model::Surface& q :
         {floor_point({0.0, 0.0, 0.0}), floor_point({2.5, 0.0, 1.0}),
          floor_point({0.3, 2.5, -0.2}, glm::normalize(dvec3(1.0, 0.3, 0.2))), floor_point({0.3, 3.1, 0.5})}) {
        const double lambert = model::lambert_irradiance(q.position, q.normal, quad);
        const model::Estimate e = model::area_light_radiance(q, quad, cubed, 1e-10, 4000000);
        const double cubature = e.value.x / (beta * q.albedo.x * quad.radiance.x);
        std::printf("Lambert %.12f, cubature %.12f (estimated error %.2e)\n", lambert, cubature,
                    e.error.x / (beta * q.albedo.x * quad.radiance.x));
        const double estimated = e.error.x / (beta * q.albedo.x * quad.radiance.x);
        EXPECT_NEAR(cubature, lambert, std::max(estimated, 1e-10 * lambert));
        EXPECT_LT(estimated, 1e-4 * std::max(lambert, 1e-3));
        compared += lambert > 0 ? 1 : 0;
    }
    EXPECT_EQ(compared, 3) << "the last point lies behind the quad: no light";
}

// The point lights' sum against the integral at points under the quad: the error falls as the
// samples grow, at the stratified rate.
TEST(AreaLights, SampledLightsConvergeToTheIntegral) {
    scene::Scene s = diffuse_scene();
    s.shading.gamma = 1.0;  // the specular part too (m = 8): the cubature's path
    std::vector<model::Surface> points;
    for (int i = 0; i < 12; ++i) {
        model::Surface p = floor_point({-1.5 + 0.27 * i, 0.0, 0.9 - 0.15 * i});
        p.specular = {0.4, 0.4, 0.4};
        p.shininess = 8.0;
        points.push_back(p);
    }
    std::vector<double> ns, errors;
    for (int n : {16, 64, 256, 1024, 4096}) {
        double squares = 0;
        int terms = 0;
        for (std::uint64_t seed = 1; seed <= 6; ++seed) {
            scene::Scene lit = s;
            lit.point_lights = scene::sample_area_light(quad_light(n, seed));
            for (const model::Surface& p : points) {
                const double exact = model::area_light_radiance(p, quad_light(n), s, 1e-9).value.y;
                const double sampled = model::radiance_before_fog(p, lit).y - model::ambient(p, s.shading).y;
                squares += std::pow((sampled - exact) / exact, 2);
                ++terms;
            }
        }
        ns.push_back(std::log(double(n)));
        errors.push_back(std::log(std::sqrt(squares / terms)));
        std::printf("%5d samples: RMS relative error %.3e\n", n, std::exp(errors.back()));
    }
    // Least-squares slope of log error against log N.
    double mx = 0, my = 0;
    for (size_t i = 0; i < ns.size(); ++i) mx += ns[i] / double(ns.size()), my += errors[i] / double(ns.size());
    double sxy = 0, sxx = 0;
    for (size_t i = 0; i < ns.size(); ++i) sxy += (ns[i] - mx) * (errors[i] - my), sxx += (ns[i] - mx) * (ns[i] - mx);
    const double order = sxy / sxx;
    std::printf("fitted order: error ~ N^%.2f\n", order);
    // Jittered strata in 2D: N^-1 in RMS for a smooth integrand; plain random sampling gives N^-0.5.
    EXPECT_LT(order, -0.8);
    EXPECT_LT(std::exp(errors.back()), 1e-3);
}

class AreaLightsGpu : public test_support::GpuTest {};

scene::Scene lit_by_area_lights(int samples) {
    scene::Scene s = test_support::small_scene(80, 56);
    s.point_lights.clear();
    s.area_lights = {quad_light(samples), disc_light(samples), sphere_light(samples)};
    return s;
}

TEST_F(AreaLightsGpu, OrientedLightsMatchTheModelInEveryMethod) {
    for (bool unspecialised : {false, true}) {
        scene::Scene s = lit_by_area_lights(200);
        s.point_lights.push_back({{-2.0, 2.5, 2.0}, {1.0, 1.0, 1.0}, std::nullopt});  // one isotropic light too
        s.point_lights.push_back({{0.5, 0.05, 1.5}, {5.0, 5.0, 5.0}, std::nullopt, false, dvec3(0.0, 1.0, 0.0)});
        // A light under the floor facing down lights nothing, not even through the floor's back.
        s.point_lights.push_back({{0.0, -0.5, 0.0}, {50.0, 50.0, 50.0}, std::nullopt, false, dvec3(0.0, -1.0, 0.0)});
        const scene::PreparedScene prepared = scene::prepare(s);
        ASSERT_EQ(prepared.scene().point_lights.size(), 603u);
        for (render::Method method : {render::Method::deferred, render::Method::deferred_naive}) {
            render::RenderOptions o{method};
            o.specialise = !unspecialised;
            const render::Frame f = test_support::gpu().renderer->render(prepared, o);
            const test_support::Comparison c = test_support::compare_with_model(f, prepared);
            std::printf("%s%s: relative %.3g, peak %.4g\n", render::method_name(method).c_str(),
                        unspecialised ? " (unspecialised)" : "", c.max_relative_error, c.peak);
            EXPECT_EQ(c.non_finite, 0);
            EXPECT_GT(c.covered_pixels, 0);
            EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(s));
        }
    }
}

// A tile behind every oriented light's plane lists none of them: a quad facing the sky over the
// scene leaves every tile the one isotropic light.
TEST_F(AreaLightsGpu, LightsFacingAwayFromATileAreCulled) {
    scene::Scene s = lit_by_area_lights(100);
    scene::AreaLight up = quad_light(100);
    up.v = -up.v;  // u x v now points up, away from everything drawn
    up.normal = -up.normal;
    s.area_lights = {up};
    s.point_lights.push_back({{-2.0, 2.5, 2.0}, {1.0, 1.0, 1.0}, std::nullopt});
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame f = test_support::gpu().renderer->render(prepared, {render::Method::deferred});
    EXPECT_GT(f.stats.covered_tiles, 0);
    EXPECT_EQ(f.stats.max_lights_per_tile, 1) << "the quad's 100 samples face away from every tile";
    const test_support::Comparison c = test_support::compare_with_model(f, prepared);
    EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(s));
    // Turned to face the scene, they are listed.
    s.area_lights = {quad_light(100)};
    const render::Frame lit = test_support::gpu().renderer->render(scene::prepare(s), {render::Method::deferred});
    EXPECT_GT(lit.stats.max_lights_per_tile, 1);
}

// The model's oriented lights differ from isotropic ones where it matters: a sample's cosine
// halves what it gives at 60 degrees, and nothing lights the emitter's back.
TEST(AreaLights, AnOrientedLightEmitsLambertsCosine) {
    scene::Scene s = diffuse_scene();
    const model::Surface p = floor_point({0.0, 0.0, 0.0});
    const dvec3 above(0.0, 2.0, 0.0);
    s.point_lights = {{above, {1.0, 1.0, 1.0}, std::nullopt}};
    const double isotropic = model::radiance_before_fog(p, s).x;
    s.point_lights[0].normal = scene::quantized_normal(glm::normalize(dvec3(std::sqrt(3.0), -1.0, 0.0)));
    EXPECT_NEAR(model::radiance_before_fog(p, s).x, 0.5 * isotropic, 1e-3 * isotropic);
    s.point_lights[0].normal = dvec3(0.0, 1.0, 0.0);
    EXPECT_EQ(model::radiance_before_fog(p, s).x, 0.0);
}

// Where point lights fail an area light (docs/failure-cases.md): a point whose distance d to the
// emitter is small against the samples' spacing h = sqrt(A / N) sees single samples, not their
// surface, and bands; the error falls as d / h grows. The floor alone (diffuse, no ambient), seen
// from above, under a 1 x 1 quad facing down at height d, and beside a strip standing on the floor
// (its lower edge on the surface it lights), each image on lavapipe against the CPU model of the
// same point lights, and then against the area lights' integrals on the same G-buffer.
struct AreaLightError {
    double max_relative = 0;  // over pixels above 1e-3 of the exact image's peak
    int non_finite = 0;
};
AreaLightError sampled_against_integral(const scene::Scene& s) {
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame f = test_support::gpu().renderer->render(prepared, {render::Method::deferred_naive});
    const test_support::Comparison model = test_support::compare_with_model(f, prepared);
    EXPECT_EQ(model.non_finite, 0);
    EXPECT_LE(model.max_relative_error, test_support::lighting_tolerance(s));
    double integral_error = 0;
    const std::vector<glm::dvec4> exact = render::shade_reference_integrals(f.gbuffer, prepared, integral_error);
    EXPECT_LT(integral_error, 0.02);
    double peak = 0;
    for (const glm::dvec4& e : exact) peak = std::max({peak, e.r, e.g, e.b});
    AreaLightError out;
    for (size_t i = 0; i < exact.size(); ++i) {
        if (exact[i].a == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const double v = f.color[4 * i + size_t(c)];
            if (!std::isfinite(v)) ++out.non_finite;
            if (exact[i][c] > 1e-3 * peak)
                out.max_relative = std::max(out.max_relative, std::abs(v - exact[i][c]) / exact[i][c]);
        }
    }
    return out;
}

scene::Scene floor_under_area_light(const scene::AreaLight& light) {
    scene::Scene s = test_support::small_scene(64, 64);
    s.objects.resize(1);  // the floor
    s.objects[0].material = {{0.6, 0.6, 0.6}, {0.0, 0.0, 0.0}, 1.0};
    s.objects[0].size = 3.0;
    s.shading.ambient = {0, 0, 0};
    s.point_lights.clear();
    s.camera.position = {0.0, 4.0, 0.01};
    s.camera.target = {0.0, 0.0, 0.0};
    s.area_lights = {light};
    return s;
}

TEST_F(AreaLightsGpu, PointLightsBandNearTheEmitterAndConvergeAwayFromIt) {
    auto panel = [](double height, int samples) {
        scene::AreaLight a;
        a.shape = scene::AreaShape::quad;
        a.center = {0.0, height, 0.0};
        a.u = {0.5, 0.0, 0.0};
        a.v = {0.0, 0.0, 0.5};  // u x v = (0, -0.25, 0): faces the floor
        a.normal = {0.0, -1.0, 0.0};
        a.radiance = {1.0, 1.0, 1.0};
        a.samples = samples;
        return floor_under_area_light(a);
    };
    const AreaLightError near16 = sampled_against_integral(panel(0.05, 16)),  // d / h = 0.2
        near1024 = sampled_against_integral(panel(0.05, 1024)),               // d / h = 1.6
        far16 = sampled_against_integral(panel(1.0, 16));                     // d / h = 4
    std::printf("panel at d = 0.05: 16 samples %.3g, 1024 samples %.3g; at d = 1: 16 samples %.3g\n", near16.max_relative,
                near1024.max_relative, far16.max_relative);
    EXPECT_EQ(near16.non_finite + near1024.non_finite + far16.non_finite, 0);
    EXPECT_GT(near16.max_relative, 1.0);  // single samples: hot spots and the dark between them
    EXPECT_LT(near1024.max_relative, near16.max_relative / 4);
    EXPECT_LT(far16.max_relative, 0.05);

    // A strip standing on the floor, facing +z, its lower edge on the floor: no spike at its foot,
    // where the floor's cosine and the emitter's vanish together (the nearest sample's kernel
    // (h/2) z / r^4 goes to 0 with the distance z); the error stays that of a point about h from
    // the emitter. (Without the emitter's cosine, the nearest sample alone would add about 4 L_e
    // there, (h/2) / r^3 times its area h^2 at r = h/2, however many samples.)
    scene::AreaLight strip;
    strip.shape = scene::AreaShape::quad;
    strip.center = {0.0, 0.25, 0.0};
    strip.u = {0.6, 0.0, 0.0};
    strip.v = {0.0, 0.25, 0.0};  // u x v = +z
    strip.normal = {0.0, 0.0, 1.0};
    strip.radiance = {1.0, 1.0, 1.0};
    strip.samples = 64;
    const AreaLightError foot = sampled_against_integral(floor_under_area_light(strip));
    std::printf("strip on the floor, 64 samples: %.3g\n", foot.max_relative);
    EXPECT_EQ(foot.non_finite, 0);
    EXPECT_LT(foot.max_relative, 0.2);
}

}  // namespace
