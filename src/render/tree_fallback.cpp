#include "render/tree_fallback.h"

#include <algorithm>

namespace render {

TreeShading tree_shading(Method method, const scene::Scene& scene) {
    const std::vector<scene::PointLight>& lights = scene.point_lights;
    if (method != Method::deferred_tree) return {method, ""};
    if (!lights.empty() &&
        std::all_of(lights.begin(), lights.end(), [](const scene::PointLight& l) { return l.range.has_value(); }))
        return {Method::deferred, "every point light has a range: the culled lists are exact, and cost less than a cut"};
    if (lights.size() < size_t(std::max(scene.tree_min_lights, 0)))
        return {Method::deferred_naive, "fewer than " + std::to_string(scene.tree_min_lights) +
                                            " point lights (tree_min_lights): every light costs less than a cut"};
    return {method, ""};
}

}  // namespace render
