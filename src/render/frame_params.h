// The per-frame constants (shared.h FrameParams) of a scene.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "shared.h"

namespace render {

// Camera-relative: the GPU's coordinates have `origin` (the camera) at (0, 0, 0).
shared::FrameParams make_frame_params(const scene::Scene& scene, uint32_t light_count, glm::dvec3 origin);

}  // namespace render
