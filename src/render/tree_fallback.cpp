#include "render/tree_fallback.h"

#include <algorithm>

namespace render {

std::string tree_fallback(Method method, const scene::Scene& scene) {
    const std::vector<scene::PointLight>& lights = scene.point_lights;
    if (method != Method::deferred_tree || lights.empty() ||
        !std::all_of(lights.begin(), lights.end(), [](const scene::PointLight& l) { return l.range.has_value(); }))
        return "";
    return "every point light has a range: the tiles' culled lists shade it exactly, within a few percent of a cut's time "
           "or faster";
}

Method shading_method(Method method, const scene::Scene& scene) {
    return tree_fallback(method, scene).empty() ? method : Method::deferred;
}

}  // namespace render
