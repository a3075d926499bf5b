// Camera matrices in Vulkan conventions: right-handed world, clip y down, depth 0..1.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace scene {

glm::dmat4 view_matrix(const Camera& camera);
glm::dmat4 projection_matrix(const Camera& camera, int width, int height);

// The float depth buffer stores 1 - near/z (about): beyond z = near * 2^25 that rounds to 1.0, the
// clear value, which the LESS depth test drops, so geometry there is not drawn. When that distance
// is nearer than the far plane, a warning saying so (without file and field); else empty.
std::string depth_range_warning(const Camera& camera);

}  // namespace scene
