#include "scene/lights.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "scene/meshes.h"
#include "scene/split_mix.h"

namespace scene {

std::vector<PointLight> generate_lights(const LightGenerator& g) {
    SplitMix64 rng{g.seed};
    std::vector<PointLight> lights(std::size_t(std::max(g.count, 0)));
    for (PointLight& light : lights) {
        light.position = rng.uniform(g.bounds_min, g.bounds_max);
        const glm::dvec3 color = rng.uniform(g.color_min, g.color_max);
        light.color = color * rng.uniform(g.intensity_min, g.intensity_max);
        light.generated = true;
    }
    return lights;
}

void expand_light_generators(Scene& scene) {
    for (const LightGenerator& g : scene.light_generators) {
        auto lights = generate_lights(g);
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
    scene.light_generators = {g};
}

}  // namespace scene
