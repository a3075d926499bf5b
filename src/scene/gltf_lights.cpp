// glTF KHR_lights_punctual lights: point, spot (as point) and directional.
#include "scene/gltf_importer.h"

#include <algorithm>

namespace scene::gltf {

void Importer::import_light(int index, const std::string& node_element, const glm::dmat4& world) {
    if (index < 0 || std::size_t(index) >= model_.lights.size())
        fail(node_element, "KHR_lights_punctual.lights[" + std::to_string(index) + "] does not exist");
    const tinygltf::Light& light = model_.lights[std::size_t(index)];
    const std::string element = "KHR_lights_punctual.lights[" + std::to_string(index) + "]";
    glm::dvec3 color(1.0);
    if (!light.color.empty()) {
        const auto& c = light.color;
        if (c.size() != 3 || !all_finite(c) || *std::min_element(c.begin(), c.end()) < 0.0)
            fail(element, "color must be 3 finite numbers >= 0");
        color = glm::dvec3(light.color[0], light.color[1], light.color[2]);
    }
    if (!std::isfinite(light.intensity) || light.intensity < 0.0) fail(element, "intensity must be a finite number >= 0");
    if (!std::isfinite(light.range) || light.range < 0.0) fail(element, "range must be a finite number > 0");
    const double peak = std::max({color.r, color.g, color.b}) * light.intensity;
    if (peak > max_radiance)
        fail(element, "color * intensity must be <= 1e+12, as in scene files (got " + format_number(peak) + ")");

    if (light.type == "directional") {
        out_.directional_lights.push_back(
            {world_axis(world, glm::dvec3(0.0, 0.0, -1.0), node_element, "light direction"), color * light.intensity});
        return;
    }
    if (light.type != "point" && light.type != "spot") {
        warn(element, "skipped: unknown light type \"" + light.type + "\"");
        return;
    }
    if (light.type == "spot") warn(element, "spot light imported as a point light (cone ignored)");
    PointLight point;
    point.position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    check_coordinates(point.position, node_element, "light position");
    point.color = color * light.intensity;
    if (light.range > 0.0) point.range = light.range;  // tinygltf: 0 = absent = infinite
    out_.point_lights.push_back(point);
}

}  // namespace scene::gltf
