#include "viewer/view_limits.h"

#include <exception>

namespace viewer {

std::string budget_problem(scene::Scene scene, VkExtent2D size, render::Method method, const scene::MemoryBudget& budget,
                           const std::string& field) {
    scene.width = int(size.width);
    scene.height = int(size.height);
    try {
        scene::check_scene_budget(scene, budget, render::uses_tile_lists(method), field);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

std::string resize_refusal(const scene::Scene& scene, VkExtent2D from, VkExtent2D to, render::Method method,
                           const scene::MemoryBudget& budget) {
    const auto size = [](VkExtent2D e) { return std::to_string(e.width) + "x" + std::to_string(e.height); };
    const std::string problem = budget_problem(scene, to, method, budget, "the window");
    if (problem.empty()) return "";
    return "resize to " + size(to) + " refused, keeping " + size(from) + ": " + problem;
}

bool needs_rebase(const scene::Camera& camera, glm::dvec3 origin) {
    const double looking = glm::length(camera.target - camera.position);
    return glm::length(camera.position - origin) > rebase_factor * looking;
}

}  // namespace viewer
