#include "scene/gltf_scene.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace scene {

void add_gltf(Scene& scene, GltfImport import, bool keep_camera) {
    const int texture_base = int(scene.textures.size());
    for (Object& o : import.objects) {
        if (o.albedo_texture >= 0) o.albedo_texture += texture_base;
        scene.objects.push_back(std::move(o));
    }
    for (Texture& t : import.textures) scene.textures.push_back(std::move(t));
    scene.point_lights.insert(scene.point_lights.end(), import.point_lights.begin(), import.point_lights.end());
    scene.directional_lights.insert(scene.directional_lights.end(), import.directional_lights.begin(),
                                    import.directional_lights.end());
    scene.warnings.insert(scene.warnings.end(), import.warnings.begin(), import.warnings.end());
    scene.files.insert(scene.files.end(), import.files.begin(), import.files.end());
    if (!keep_camera) scene.camera = import.camera ? *import.camera : framing_camera(import.bounds_min, import.bounds_max);
}

Camera framing_camera(glm::dvec3 lo, glm::dvec3 hi) {
    Camera c;
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = std::max(0.5 * glm::length(hi - lo), 1e-3);
    const double distance = 1.1 * radius / std::sin(0.5 * c.fov_y_deg * std::numbers::pi / 180.0);
    c.target = centre;
    c.position = centre + distance * glm::normalize(glm::dvec3(0.4, 0.7, 1.0));  // 35 degrees above
    c.up = {0.0, 1.0, 0.0};
    c.near_plane = std::max(distance - radius, distance * 1e-3) * 0.5;
    c.far_plane = (distance + radius) * 2.0;
    return c;
}

Scene scene_from_gltf(const std::string& path, const MemoryBudget& budget) {
    Scene s;
    s.source = path;
    GltfImport import = import_gltf(path, budget);
    const bool lit = !import.point_lights.empty() || !import.directional_lights.empty();
    add_gltf(s, std::move(import), false);
    if (!lit) {
        s.directional_lights = {{glm::normalize(glm::dvec3(-0.5, -1.0, -0.7)), {1.0, 0.97, 0.9}},
                                {glm::normalize(glm::dvec3(0.7, -0.3, 0.6)), {0.3, 0.33, 0.4}}};
        s.shading.ambient = {0.2, 0.2, 0.2};
    }
    return s;
}

bool is_gltf_path(const std::string& path) {
    std::string lower = path;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    return lower.ends_with(".gltf") || lower.ends_with(".glb");
}

}  // namespace scene
