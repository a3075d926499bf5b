// Where deferred-tree shades with another method's passes instead of its cut (docs/methods.md,
// "When deferred-tree falls back").
#pragma once

#include <string>

#include "render/method.h"
#include "scene/scene.h"

namespace render {

// The passes that shade a scene for a method, and why they are not the method's own.
struct TreeShading {
    Method passes = Method::deferred;  // the method whose passes run
    std::string fallback;              // why deferred-tree does not cut; "" where `passes` is the method asked for
};

// How `method` shades `scene` (prepared: its lights' ranges assigned and the negligible ones
// removed). Every method but deferred-tree runs its own passes; deferred-tree falls back:
//
// - to deferred's, where every point light has a range: a tile's culled list then holds exactly
//   the lights that reach it, so it gives the exact image (a proven bound of 0) at the culling's
//   cost, which the cut does not beat where ranges merge poorly (a node takes its shortest range):
//   measured on assets/many_lights.json, 4096 lights at 640x360, the cut took 2.4x deferred's time
//   with the file's ranges and 1.24x with ranges that reach every light, and 0.96x at E = 1 there,
//   the most this gives away;
// - else to deferred-naive's, below scene.tree_min_lights point lights, where every light costs
//   less than a cut: the cut pass alone costs 0.2-0.65 of every light's lighting there, and the
//   lighting with the cut 0.65-1.1 of it (E = 0.05). Measured with the cut forced, all passes but
//   the G-buffer: 1.15x, 0.96x and 0.96x deferred-naive's time at 1024, 2048 and 4096 lights on the
//   default scene (320x180), 1.74x and 1.26x at 1024 and 2048 on many_lights at full reach
//   (480x270), 2.3-3.5x at 16 lights; at E = 0.2 and 1024 lights 0.71x (what this gives away).
//   docs/methods.md, "Few lights: every light", has the table.
TreeShading tree_shading(Method method, const scene::Scene& scene);

}  // namespace render
