// The reference method: the CPU double-precision model (model/phong.h) on a G-buffer read back.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "model/phong.h"
#include "render/gbuffer_contents.h"
#include "scene/prepared_scene.h"
#include "scene/scene.h"

namespace render {

// The surface the model shades at `pixel` of a G-buffer (one that covers it), as the lighting
// pass reads it there.
model::Surface gbuffer_surface(const GBufferContents& gbuffer, size_t pixel);

// The CPU model applied to every pixel of a G-buffer, in double precision: RGBA per pixel
// (A = coverage). Lights are taken as they are (generators must be expanded; ranges are honoured
// where set). Uses every hardware thread.
std::vector<glm::dvec4> shade_reference(const GBufferContents& gbuffer, const scene::Scene& scene);

// The same with `prepared`'s area lights as their integrals (model::shade_with_area_lights): their
// samples left out, the rest of its lights as they are. `error` receives the greatest of the
// integrals' error estimates relative to the pixel's value.
std::vector<glm::dvec4> shade_reference_integrals(const GBufferContents& gbuffer, const scene::PreparedScene& prepared,
                                                  double& error);

}  // namespace render
