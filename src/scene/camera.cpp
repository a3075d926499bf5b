#include "scene/camera.h"

#include <glm/gtc/matrix_transform.hpp>

namespace scene {

glm::dmat4 view_matrix(const Camera& camera) { return glm::lookAtRH(camera.position, camera.target, camera.up); }

glm::dmat4 projection_matrix(const Camera& camera, int width, int height) {
    glm::dmat4 p = glm::perspectiveRH_ZO(glm::radians(camera.fov_y_deg), double(width) / double(height),
                                         camera.near_plane, camera.far_plane);
    p[1][1] = -p[1][1];  // Vulkan's framebuffer y points down
    return p;
}

}  // namespace scene
