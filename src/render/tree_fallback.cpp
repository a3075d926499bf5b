#include "render/tree_fallback.h"

#include <algorithm>

namespace render {

TreeShading tree_shading(Method method, const scene::Scene& scene) {
    const std::vector<scene::PointLight>& lights = scene.point_lights;
    if (method != Method::deferred_tree) return {method, ""};
    if (!lights.empty() &&
        std::all_of(lights.begin(), lights.end(), [](const scene::PointLight& l) { return l.range.has_value(); }))
        return {Method::deferred,
                "every point light has a range: the tiles' culled lists shade it exactly, within a few percent of a "
                "cut's time or faster"};
    if (lights.size() < size_t(std::max(scene.tree_min_lights, 0)))
        return {Method::deferred_naive, "fewer than " + std::to_string(scene.tree_min_lights) +
                                            " point lights (attenuation.tree_min_lights): every light, exactly, costs "
                                            "less than a cut"};
    return {method, ""};
}

}  // namespace render
