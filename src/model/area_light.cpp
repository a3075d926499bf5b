#include "model/area_light.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "scene/area_lights.h"

namespace model {
namespace {

double largest(dvec3 x) { return std::max({std::abs(x.x), std::abs(x.y), std::abs(x.z)}); }

// What the emitter's point at (s, t) gives s per unit of the square: L_e cos_e att(r) direct(...)
// times the emitter's area; `shading` is the scene's, its beta 0 where the diffuse part is left out.
struct Integrand {
    const Surface& surface;
    const scene::AreaLight& light;
    const scene::Scene& scene;
    scene::Shading shading;
    dvec3 n, v;
    double area;

    dvec3 operator()(double s, double t) const {
        dvec3 y(0.0), normal(0.0);
        scene::emitter_point(light, s, t, y, normal);
        const dvec3 to_light = y - surface.position;
        const double r = glm::length(to_light);
        if (r == 0.0) return dvec3(0.0);  // a set of measure zero
        const dvec3 l = to_light / r;
        const double cosine = std::max(-glm::dot(normal, l), 0.0);
        if (cosine == 0.0) return dvec3(0.0);
        // Full reach: the attenuation without the range window, and r uncapped (the samples'
        // MIN_LIGHT_DISTANCE cap is a guard of the point lights, not part of the emitter).
        double att = 1.0;
        if (scene.attenuation.model == scene::AttenuationModel::inverse_square) att = 1.0 / (r * r);
        if (scene.attenuation.model == scene::AttenuationModel::polynomial)
            att = 1.0 / (scene.attenuation.kc + scene.attenuation.kl * r + scene.attenuation.kq * r * r);
        return direct(surface, n, v, l, light.radiance * (cosine * att * area), shading);
    }
};

// 3-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 3> gl_node = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr std::array<double, 3> gl_weight = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};

struct Cell {
    double s0, s1, t0, t1;
};

dvec3 gauss(const Integrand& f, const Cell& c, long& evaluations) {
    dvec3 sum(0.0);
    const double hs = 0.5 * (c.s1 - c.s0), ht = 0.5 * (c.t1 - c.t0), ms = 0.5 * (c.s0 + c.s1), mt = 0.5 * (c.t0 + c.t1);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) sum += gl_weight[i] * gl_weight[j] * f(ms + hs * gl_node[i], mt + ht * gl_node[j]);
    evaluations += 9;
    return sum * (hs * ht);
}

// Refines `cell` (whose own estimate is `whole`) until its four children agree with it within
// `tolerance` x its share of the square, or the budget is spent.
void refine(const Integrand& f, const Cell& c, dvec3 whole, double tolerance, long budget, int depth, Estimate& out) {
    const double ms = 0.5 * (c.s0 + c.s1), mt = 0.5 * (c.t0 + c.t1);
    const std::array<Cell, 4> children = {Cell{c.s0, ms, c.t0, mt}, Cell{ms, c.s1, c.t0, mt}, Cell{c.s0, ms, mt, c.t1},
                                          Cell{ms, c.s1, mt, c.t1}};
    std::array<dvec3, 4> parts;
    dvec3 sum(0.0);
    for (int i = 0; i < 4; ++i) sum += parts[size_t(i)] = gauss(f, children[size_t(i)], out.evaluations);
    const dvec3 difference = glm::abs(sum - whole);
    const double share = (c.s1 - c.s0) * (c.t1 - c.t0);
    if (largest(difference) <= tolerance * share || depth >= 12 || out.evaluations >= budget) {
        out.value += sum;
        out.error += difference;
        return;
    }
    for (int i = 0; i < 4; ++i) refine(f, children[size_t(i)], parts[size_t(i)], tolerance, budget, depth + 1, out);
}

Estimate cubature(const Integrand& f, double relative, long budget) {
    constexpr int grid = 16;
    std::array<Cell, grid * grid> cells;
    std::array<dvec3, grid * grid> first;
    Estimate out;
    dvec3 total(0.0);
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
            const Cell c{double(i) / grid, double(i + 1) / grid, double(j) / grid, double(j + 1) / grid};
            cells[size_t(i * grid + j)] = c;
            total += first[size_t(i * grid + j)] = gauss(f, c, out.evaluations);
        }
    // The smallest a tolerance may be: the part of the sum that double rounding leaves.
    const double tolerance = std::max(relative * largest(total), 1e-300);
    for (size_t k = 0; k < cells.size(); ++k) refine(f, cells[k], first[k], tolerance, budget, 0, out);
    return out;
}

}  // namespace

double lambert_irradiance(dvec3 p, dvec3 n, const scene::AreaLight& light) {
    std::array<dvec3, 4> polygon;
    size_t corners = 0;
    if (light.shape == scene::AreaShape::quad) {
        const dvec3 corner = light.center - 0.5 * light.u - 0.5 * light.v;
        polygon = {corner, corner + light.u, corner + light.u + light.v, corner + light.v};
        corners = 4;
    } else if (light.shape == scene::AreaShape::triangle) {
        polygon = {light.center, light.center + light.u, light.center + light.v, dvec3(0.0)};
        corners = 3;
    } else {
        return 0.0;
    }
    // p must lie in front of the emitting side.
    if (!(glm::dot(light.normal, p - polygon[0]) > 0.0)) return 0.0;
    // Clip to p's upper half-space n . (y - p) >= 0 (Sutherland-Hodgman against one plane).
    std::array<dvec3, 8> clipped;
    size_t count = 0;
    for (size_t i = 0; i < corners; ++i) {
        const dvec3 a = polygon[i] - p, b = polygon[(i + 1) % corners] - p;
        const double da = glm::dot(n, a), db = glm::dot(n, b);
        if (da >= 0.0) clipped[count++] = a;
        if ((da >= 0.0) != (db >= 0.0)) clipped[count++] = a + (b - a) * (da / (da - db));
    }
    if (count < 3) return 0.0;
    double sum = 0.0;
    for (size_t i = 0; i < count; ++i) {
        const dvec3 a = glm::normalize(clipped[i]), b = glm::normalize(clipped[(i + 1) % count]);
        const dvec3 c = glm::cross(a, b);
        const double length = glm::length(c);
        if (length == 0.0) continue;
        sum += std::atan2(length, glm::dot(a, b)) * glm::dot(n, c / length);
    }
    return 0.5 * std::abs(sum);
}

Estimate area_light_radiance(const Surface& s, const scene::AreaLight& light, const scene::Scene& scene, double relative,
                             long budget) {
    const double len = glm::length(s.normal);
    const dvec3 n = len > 0.0 ? s.normal / len : dvec3(0.0);
    const dvec3 to_camera = scene.camera.position - s.position;
    const double d = glm::length(to_camera);
    const dvec3 v = d > 0.0 ? to_camera / d : n;
    if (len == 0.0) return {};
    const bool closed_form = (light.shape == scene::AreaShape::quad || light.shape == scene::AreaShape::triangle) &&
                             scene.attenuation.model == scene::AttenuationModel::inverse_square;
    scene::Shading shading = scene.shading;
    if (closed_form) shading.beta = 0.0;  // Lambert's formula gives the diffuse part
    const Integrand f{s, light, scene, shading, n, v, scene::area_of(light)};
    const bool specular = scene.shading.gamma > 0.0 && largest(s.specular) > 0.0;
    Estimate out = closed_form && !specular ? Estimate{} : cubature(f, relative, budget);
    if (closed_form) out.value += scene.shading.beta * s.albedo * light.radiance * lambert_irradiance(s.position, n, light);
    return out;
}

dvec3 shade_with_area_lights(const Surface& s, const scene::Scene& scene, const std::vector<scene::AreaLight>& area_lights,
                             dvec3* error, double relative, long budget) {
    dvec3 sum = radiance_before_fog(s, scene), errors(0.0);
    for (const scene::AreaLight& light : area_lights) {
        const Estimate e = area_light_radiance(s, light, scene, relative, budget);
        sum += e.value;
        errors += e.error;
    }
    const double f = fog_visibility(scene.fog, glm::length(scene.camera.position - s.position));
    if (error) *error = f * errors;
    return f * sum + (1.0 - f) * scene.fog.color;
}

}  // namespace model
