// The reference method: the CPU double-precision model (model/phong.h) on a G-buffer read back.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "model/phong.h"
#include "render/gbuffer_contents.h"
#include "scene/scene.h"

namespace render {

// The surface the model shades at `pixel` of a G-buffer (one that covers it), as the lighting
// pass reads it there.
model::Surface gbuffer_surface(const GBufferContents& gbuffer, size_t pixel);

// The CPU model applied to every pixel of a G-buffer, in double precision: RGBA per pixel
// (A = coverage). Lights are taken as they are (generators must be expanded; ranges are honoured
// where set). Uses every hardware thread.
std::vector<glm::dvec4> shade_reference(const GBufferContents& gbuffer, const scene::Scene& scene);

}  // namespace render
