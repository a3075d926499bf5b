// Where deferred-tree shades with deferred's passes instead of its cut: a scene whose every point
// light has a range (docs/methods.md, "When deferred-tree falls back to culling").
#pragma once

#include <string>

#include "render/method.h"
#include "scene/scene.h"

namespace render {

// Why deferred-tree shades `scene` (prepared: its lights' ranges assigned) with the tiles' culled
// lists, deferred's passes; "" where its cut is the one to run, and for every other method.
//
// Where every point light has a range, a tile's culled list holds exactly the lights that reach
// it, so it gives the exact image (a proven bound of 0) at the culling's cost, which the cut does
// not beat where ranges merge poorly (a node takes its shortest range): measured on
// assets/many_lights.json, 4096 lights at 640x360, the cut took 2.4x deferred's time with the
// file's ranges and 1.24x with ranges that reach every light, and 0.96x at E = 1 there, the most
// this fall-back gives away.
std::string tree_fallback(Method method, const scene::Scene& scene);

// The method whose passes shade `scene` for `method`: deferred where tree_fallback gives a reason,
// else `method` itself.
Method shading_method(Method method, const scene::Scene& scene);

}  // namespace render
