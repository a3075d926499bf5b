#include "scene/lights.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/gtc/constants.hpp>

#include "scene/meshes.h"
#include "scene/split_mix.h"

namespace scene {

namespace {

// x moved on by `travel` inside [lo, hi], reflected at each end (a triangle wave of period 2 (hi - lo)).
double reflected(double x, double travel, double lo, double hi) {
    const double width = hi - lo;
    if (!(width > 0)) return x;
    double u = std::fmod(x - lo + travel, 2.0 * width);
    if (u < 0) u += 2.0 * width;
    return std::clamp(u <= width ? lo + u : hi - (u - width), lo, hi);
}

// Where a light that is at `start` at time 0 is at `time`, with its own velocity drawn from `rng`.
glm::dvec3 moved(const LightGenerator& g, glm::dvec3 start, double time, SplitMix64& rng) {
    const double speed = rng.uniform(0.0, g.motion.speed);
    if (g.motion.kind == MotionKind::drift) {
        // A direction uniform on the sphere: z uniform in [-1, 1), the azimuth uniform.
        const double z = rng.uniform(-1.0, 1.0), azimuth = rng.uniform(0.0, 2.0 * glm::pi<double>());
        const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
        const glm::dvec3 travel = speed * time * glm::dvec3(s * std::cos(azimuth), s * std::sin(azimuth), z);
        return {reflected(start.x, travel.x, g.bounds_min.x, g.bounds_max.x),
                reflected(start.y, travel.y, g.bounds_min.y, g.bounds_max.y),
                reflected(start.z, travel.z, g.bounds_min.z, g.bounds_max.z)};
    }
    // Orbit: about the vertical axis through the bounds' centre, either way round.
    const double sense = rng.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
    const glm::dvec2 centre =
        0.5 * (glm::dvec2(g.bounds_min.x, g.bounds_min.z) + glm::dvec2(g.bounds_max.x, g.bounds_max.z));
    const glm::dvec2 arm = glm::dvec2(start.x, start.z) - centre;
    const double radius = glm::length(arm);
    if (!(radius > 0)) return start;
    const double angle = sense * speed * time / radius, c = std::cos(angle), s = std::sin(angle);
    return {centre.x + c * arm.x - s * arm.y, start.y, centre.y + s * arm.x + c * arm.y};
}

}  // namespace

std::vector<PointLight> generate_lights(const LightGenerator& g, double time) {
    SplitMix64 rng{g.seed};
    // The velocities' own stream, so that a generator's lights at time 0 are the same with any motion.
    SplitMix64 velocity{g.seed ^ 0x6D6F74696F6E0000ull};
    std::vector<PointLight> lights(std::size_t(std::max(g.count, 0)));
    for (PointLight& light : lights) {
        light.position = rng.uniform(g.bounds_min, g.bounds_max);
        const glm::dvec3 color = rng.uniform(g.color_min, g.color_max);
        light.color = color * rng.uniform(g.intensity_min, g.intensity_max);
        light.generated = true;
        // At time 0 exactly where the still generator puts it (moving it by 0 would round).
        if (g.motion.kind != MotionKind::none && time != 0) light.position = moved(g, light.position, time, velocity);
    }
    return lights;
}

bool has_moving_lights(const Scene& scene) {
    return std::any_of(scene.light_generators.begin(), scene.light_generators.end(), [](const LightGenerator& g) {
        return g.motion.kind != MotionKind::none && g.motion.speed > 0 && g.count > 0;
    });
}

void expand_light_generators(Scene& scene) {
    for (const LightGenerator& g : scene.light_generators) {
        auto lights = generate_lights(g, scene.time);
        scene.point_lights.insert(scene.point_lights.end(), lights.begin(), lights.end());
    }
    scene.light_generators.clear();
}

std::optional<double> cutoff_range(const Attenuation& att, double max_color, double epsilon) {
    if (epsilon <= 0.0) return std::nullopt;  // exact: no light is ever cut
    if (max_color <= 0.0) return 0.0;
    const double ratio = max_color / epsilon;  // the range solves 1/att(R) = ratio
    switch (att.model) {
        case AttenuationModel::none: return std::nullopt;
        case AttenuationModel::inverse_square: return std::sqrt(ratio);
        case AttenuationModel::polynomial: {
            const double c = att.kc - ratio;  // kq R^2 + kl R + c = 0
            if (c >= 0.0) return 0.0;         // att(0) * max_color <= epsilon already
            if (att.kq > 0.0) return (-att.kl + std::sqrt(att.kl * att.kl - 4.0 * att.kq * c)) / (2.0 * att.kq);
            if (att.kl > 0.0) return -c / att.kl;
            return std::nullopt;  // constant attenuation above epsilon: reaches everywhere
        }
    }
    return std::nullopt;
}

int assign_light_ranges(Scene& scene) {
    const auto before = scene.point_lights.size();
    for (PointLight& light : scene.point_lights) {
        if (light.range) continue;
        const double peak = std::max({light.color.r, light.color.g, light.color.b});
        light.range = cutoff_range(scene.attenuation, peak, scene.attenuation.cutoff);
    }
    // A range shorter than the model's MIN_LIGHT_DISTANCE (min_light_range) reaches nothing; removing such
    // lights also keeps the GPU's encoding safe, where a range of 0 means unlimited.
    std::erase_if(scene.point_lights, [](const PointLight& l) { return l.range && !(*l.range >= min_light_range); });
    return int(before - scene.point_lights.size());
}

void replace_lights(Scene& scene, int count) {
    LightGenerator g;
    g.count = count;
    if (!scene.objects.empty()) {
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const Object& object : scene.objects)
            for (const glm::dvec3& p : world_mesh(object).positions) {
                lo = glm::min(lo, p);
                hi = glm::max(hi, p);
            }
        // Lights hover over the geometry: from slightly above its lowest point to a margin above its top.
        const double margin = 0.1 * std::max(glm::length(hi - lo), 1e-3);
        g.bounds_min = glm::dvec3(lo.x, lo.y + margin, lo.z);
        g.bounds_max = glm::dvec3(hi.x, hi.y + margin, hi.z);
    }
    // The lights move as the scene's did: a moving scene stays one at another light count.
    for (const LightGenerator& old : scene.light_generators)
        if (old.motion.kind != MotionKind::none) {
            g.motion = old.motion;
            break;
        }
    scene.light_generators = {g};
}

}  // namespace scene
