#include "model/phong.h"

#include <algorithm>
#include <cmath>

namespace model {
namespace {

dvec3 normalized_or_zero(dvec3 x) {
    const double len = glm::length(x);
    return len > 0.0 ? x / len : dvec3(0.0);
}

}  // namespace

double power(double x, double m) {
    if (m == 0.0) return 1.0;
    return x > 0.0 ? std::pow(x, m) : 0.0;
}

double attenuation(const scene::Attenuation& att, double r) {
    r = std::max(r, min_light_distance);
    switch (att.model) {
        case scene::AttenuationModel::none: return 1.0;
        case scene::AttenuationModel::inverse_square: return 1.0 / (r * r);
        case scene::AttenuationModel::polynomial: return 1.0 / (att.kc + att.kl * r + att.kq * r * r);
    }
    return 1.0;
}

double range_window(double r, std::optional<double> range) {
    if (!range) return 1.0;
    const double x = r / *range;
    const double t = std::clamp(1.0 - x * x * x * x, 0.0, 1.0);
    return t * t;
}

double emitter_cosine(dvec3 normal, dvec3 w) { return std::max(glm::dot(normal, w), 0.0); }

dvec3 reflection(dvec3 l, dvec3 n) { return 2.0 * glm::dot(l, n) * n - l; }

std::optional<dvec3> half_vector(dvec3 l, dvec3 v) {
    const dvec3 h = l + v;
    const double len = glm::length(h);
    if (len == 0.0) return std::nullopt;
    return h / len;
}

dvec3 direct(const Surface& s, dvec3 n, dvec3 v, dvec3 l, dvec3 radiance, const scene::Shading& shading) {
    const double n_dot_l = glm::dot(n, l);
    if (n_dot_l <= 0.0) return dvec3(0.0);  // light behind the surface: neither diffuse nor specular
    double cos_spec = 0.0;
    if (shading.specular == scene::SpecularModel::phong) {
        cos_spec = std::clamp(glm::dot(reflection(l, n), v), 0.0, 1.0);  // a cosine: rounding may pass 1
    } else if (auto h = half_vector(l, v)) {
        cos_spec = std::clamp(glm::dot(n, *h), 0.0, 1.0);
    }
    const dvec3 brdf = shading.beta * s.albedo + shading.gamma * s.specular * power(cos_spec, s.shininess);
    return radiance * n_dot_l * brdf;
}

dvec3 ambient(const Surface& s, const scene::Shading& shading) { return shading.alpha * s.albedo * shading.ambient; }

double fog_visibility(const scene::Fog& fog, double d) {
    if (!fog.enabled) return 1.0;
    if (fog.end == fog.start) return d < fog.start ? 1.0 : 0.0;
    return std::clamp((fog.end - d) / (fog.end - fog.start), 0.0, 1.0);
}

dvec3 radiance_before_fog(const Surface& s, const scene::Scene& scene) {
    const dvec3 n = normalized_or_zero(s.normal);
    const dvec3 to_camera = scene.camera.position - s.position;
    const double d = glm::length(to_camera);
    const dvec3 v = d > 0.0 ? to_camera / d : n;

    dvec3 sum = ambient(s, scene.shading);
    for (const scene::PointLight& light : scene.point_lights) {
        const dvec3 to_light = light.position - s.position;
        const double r = glm::length(to_light);
        // Beyond its range a light's window is 0 and so is its term: skipped, the sum unchanged
        // (the scene's lights are finite, so no 0 * inf would have made it NaN).
        if (light.range && r >= *light.range) continue;
        const dvec3 l = r > 0.0 ? to_light / r : n;  // light on the point: head-on
        double att = attenuation(scene.attenuation, r) * range_window(r, light.range);
        if (light.normal) att *= emitter_cosine(*light.normal, -l);
        sum += direct(s, n, v, l, att * light.color, scene.shading);
    }
    for (const scene::DirectionalLight& light : scene.directional_lights)
        sum += direct(s, n, v, -normalized_or_zero(light.direction), light.color, scene.shading);
    return sum;
}

dvec3 shade(const Surface& s, const scene::Scene& scene) {
    const double f = fog_visibility(scene.fog, glm::length(scene.camera.position - s.position));
    return f * radiance_before_fog(s, scene) + (1.0 - f) * scene.fog.color;
}

dvec3 empty_pixel(const scene::Scene& scene) { return scene.fog.enabled ? scene.fog.color : scene.background; }

}  // namespace model
