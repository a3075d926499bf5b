// Camera matrices in Vulkan conventions: right-handed world, clip y down, depth 0..1.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace scene {

glm::dmat4 view_matrix(const Camera& camera);
glm::dmat4 projection_matrix(const Camera& camera, int width, int height);

}  // namespace scene
