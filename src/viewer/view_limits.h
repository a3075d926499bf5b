// What the viewer checks before it remakes the per-view targets or the scene on the GPU, without
// a window (the tests call these directly):
// a size (a resized window, a scripted resize) against the memory budget, as `render` checks the
// image before opening the device.
#pragma once

#include <string>

#include <vulkan/vulkan.h>

#include "render/renderer.h"
#include "scene/scene.h"
#include "scene/scene_budget.h"

namespace viewer {

// "" when `scene` at `size` (lights as they are: generators unexpanded) shaded by `method` fits
// `budget`; else one line naming the size and the budget. `field` names what asked ("the window").
std::string budget_problem(scene::Scene scene, VkExtent2D size, render::Method method, const scene::MemoryBudget& budget,
                           const std::string& field);

// "" when the window may go from `from` to `to`; else the one-line refusal (the size is kept).
std::string resize_refusal(const scene::Scene& scene, VkExtent2D from, VkExtent2D to, render::Method method,
                           const scene::MemoryBudget& budget);
}  // namespace viewer
