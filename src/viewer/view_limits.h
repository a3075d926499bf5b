// What the viewer checks before it remakes the per-view targets or the scene on the GPU, without
// a window (the tests call these directly):
// - a size (a resized window, a scripted resize) against the memory budget, as `render` checks
//   the image before opening the device;
// - how far the camera may fly from the origin the GPU's coordinates are relative to.
#pragma once

#include <string>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "render/method.h"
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

// The GPU works relative to an origin (render::GpuScene::origin) so that float keeps its
// precision near the camera: a coordinate of magnitude x rounds by up to x * 2^-24 (fp32; the
// fp16 G-buffer: x * 2^-11). `render` puts the origin at the camera, so a surface the camera
// looks at from distance r rounds by r * 2^-24. With the origin at distance d from the camera,
// its coordinates reach d + r: (1 + d / r) times that rounding, in the vertices, the lights and
// the G-buffer alike. The viewer re-uploads the scene relative to the camera once d exceeds
// rebase_factor * r (r: the camera's distance to its target, what it looks at), which keeps the
// rounding within 1 + 3 = 4 times render's (2 of fp32's 24 bits, of fp16's 11) and never fires
// while orbiting about the target the origin was made at (there d <= 2r).
inline constexpr double rebase_factor = 3.0;
bool needs_rebase(const scene::Camera& camera, glm::dvec3 origin);

}  // namespace viewer
