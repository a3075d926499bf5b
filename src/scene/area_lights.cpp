#include "scene/area_lights.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/meshes.h"
#include "scene/split_mix.h"

namespace scene {
namespace {

constexpr double pi = std::numbers::pi;

// Two unit vectors completing n to an orthonormal frame (Duff et al. 2017, branchless).
void frame_of(glm::dvec3 n, glm::dvec3& a, glm::dvec3& b) {
    const double sign = std::copysign(1.0, n.z);
    const double p = -1.0 / (sign + n.z), q = n.x * n.y * p;
    a = {1.0 + sign * n.x * n.x * p, sign * q, -sign * n.x};
    b = {q, sign + n.y * n.y * p, -n.y};
}

}  // namespace

void emitter_point(const AreaLight& light, double s, double t, glm::dvec3& position, glm::dvec3& normal) {
    switch (light.shape) {
        case AreaShape::quad:
            position = light.center + (s - 0.5) * light.u + (t - 0.5) * light.v;
            normal = light.normal;
            return;
        case AreaShape::disc: {
            glm::dvec3 a, b;
            frame_of(light.normal, a, b);
            const double r = light.radius * std::sqrt(s), phi = 2.0 * pi * t;
            position = light.center + r * (std::cos(phi) * a + std::sin(phi) * b);
            normal = light.normal;
            return;
        }
        case AreaShape::sphere: {
            const double z = 1.0 - 2.0 * s, ring = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.0 * pi * t;
            normal = {ring * std::cos(phi), ring * std::sin(phi), z};
            position = light.center + light.radius * normal;
            return;
        }
        case AreaShape::triangle: {  // (1 - sqrt s) a + sqrt s ((1 - t) b + t c): uniform
            const double root = std::sqrt(s);
            position = light.center + root * ((1.0 - t) * light.u + t * light.v);
            normal = light.normal;
            return;
        }
    }
}

double area_of(const AreaLight& light) {
    switch (light.shape) {
        case AreaShape::quad: return glm::length(glm::cross(light.u, light.v));
        case AreaShape::disc: return pi * light.radius * light.radius;
        case AreaShape::sphere: return 4.0 * pi * light.radius * light.radius;
        case AreaShape::triangle: return 0.5 * glm::length(glm::cross(light.u, light.v));
    }
    return 0.0;
}

std::vector<PointLight> sample_area_light(const AreaLight& light) {
    const std::int64_t n = std::max(light.samples, 0);
    std::vector<PointLight> out;
    out.reserve(std::size_t(n));
    if (n == 0) return out;
    SplitMix64 rng{light.seed};
    const glm::dvec3 color = light.radiance * (area_of(light) / double(n));
    // Row j holds the samples floor(j n / rows) .. floor((j + 1) n / rows) - 1, and is as tall as
    // its share of them: every cell has area 1 / n.
    const std::int64_t rows = std::max<std::int64_t>(1, std::llround(std::sqrt(double(n))));
    for (std::int64_t j = 0; j < rows; ++j) {
        const std::int64_t first = j * n / rows, last = (j + 1) * n / rows, cells = last - first;
        for (std::int64_t i = 0; i < cells; ++i) {
            const double s = (double(i) + rng.uniform(0.0, 1.0)) / double(cells);
            const double t = (double(first) + double(cells) * rng.uniform(0.0, 1.0)) / double(n);
            PointLight p;
            glm::dvec3 normal(0.0);
            emitter_point(light, s, t, p.position, normal);
            p.normal = quantized_normal(normal);
            p.color = color;
            p.generated = true;
            out.push_back(p);
        }
    }
    return out;
}

void expand_area_lights(Scene& scene) {
    for (size_t i = 0; i < scene.area_lights.size(); ++i) {
        auto lights = sample_area_light(scene.area_lights[i]);
        for (PointLight& l : lights) l.area_light = int(i);
        scene.point_lights.insert(scene.point_lights.end(), lights.begin(), lights.end());
    }
    scene.area_lights.clear();
}

std::vector<AreaLight> emissive_area_lights(const std::vector<Object>& objects, int samples) {
    struct Emitter {
        AreaLight light;
        double area;
    };
    std::vector<Emitter> emitters;
    double total = 0;
    for (const Object& o : objects) {
        if (!(std::max({o.material.emission.x, o.material.emission.y, o.material.emission.z}) > 0.0)) continue;
        const Mesh mesh = world_mesh(o);
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            AreaLight a;
            a.shape = AreaShape::triangle;
            a.center = mesh.positions[mesh.indices[i]];
            a.u = mesh.positions[mesh.indices[i + 1]] - a.center;
            a.v = mesh.positions[mesh.indices[i + 2]] - a.center;
            const glm::dvec3 n = glm::cross(a.u, a.v);
            if (!(glm::length(n) > 0.0)) continue;  // no area in world space (a zero scale)
            a.normal = glm::normalize(n);
            a.radiance = o.material.emission;
            emitters.push_back({a, area_of(a)});
            total += emitters.back().area;
        }
    }
    // Samples by area, at least one a triangle; seeds from the triangle's place in the list.
    std::vector<AreaLight> out;
    for (size_t i = 0; i < emitters.size(); ++i) {
        AreaLight a = emitters[i].light;
        a.samples = std::max(1, int(std::lround(double(samples) * emitters[i].area / total)));
        a.seed = i + 1;
        out.push_back(a);
    }
    return out;
}

void quantize_normals(Scene& scene) {
    for (PointLight& l : scene.point_lights)
        if (l.normal) l.normal = quantized_normal(*l.normal);
}

std::uint32_t normal_code(glm::dvec3 n) {
    // The octahedral map: n / |n|_1 onto the octahedron, its lower half folded over the upper.
    const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
    double u = l1 > 0.0 ? n.x / l1 : 0.0, v = l1 > 0.0 ? n.y / l1 : 0.0;
    if (n.z < 0.0) {
        const double fu = (1.0 - std::abs(v)) * (u >= 0.0 ? 1.0 : -1.0);
        const double fv = (1.0 - std::abs(u)) * (v >= 0.0 ? 1.0 : -1.0);
        u = fu, v = fv;
    }
    const double top = double(normal_code_steps - 1);
    const auto step = [&](double x) {
        return std::uint32_t(std::clamp(std::lround((x * 0.5 + 0.5) * top), 0L, long(top)));
    };
    return step(u) * normal_code_steps + step(v);
}

glm::dvec3 decode_normal(std::uint32_t code) {
    const double top = double(normal_code_steps - 1);
    const double u = double(code / normal_code_steps % normal_code_steps) / top * 2.0 - 1.0;
    const double v = double(code % normal_code_steps) / top * 2.0 - 1.0;
    glm::dvec3 p(u, v, 1.0 - std::abs(u) - std::abs(v));
    if (p.z < 0.0) {
        const double fu = (1.0 - std::abs(v)) * (u >= 0.0 ? 1.0 : -1.0);
        const double fv = (1.0 - std::abs(u)) * (v >= 0.0 ? 1.0 : -1.0);
        p.x = fu, p.y = fv;
    }
    return glm::normalize(p);
}

}  // namespace scene
