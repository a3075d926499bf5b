#include "scene/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include "scene/message_format.h"

namespace scene {

glm::dmat4 view_matrix(const Camera& camera) { return glm::lookAtRH(camera.position, camera.target, camera.up); }

glm::dmat4 projection_matrix(const Camera& camera, int width, int height) {
    glm::dmat4 p = glm::perspectiveRH_ZO(glm::radians(camera.fov_y_deg), double(width) / double(height), camera.near_plane,
                                         camera.far_plane);
    p[1][1] = -p[1][1];  // Vulkan's framebuffer y points down
    return p;
}

std::string depth_range_warning(const Camera& camera) {
    constexpr double depth_steps = 0x1p25;  // 1 - 2^-25 is where float rounds up to 1
    const double drawn_to = camera.near_plane * depth_steps;
    if (drawn_to >= camera.far_plane) return {};
    return "near " + format_number(camera.near_plane) + " with far " + format_number(camera.far_plane) +
           " draws nothing beyond about " + format_rounded(drawn_to) +
           " from the camera (the float depth buffer rounds it to the far plane); a near of at least " +
           format_rounded(camera.far_plane / depth_steps) + " avoids it";
}

}  // namespace scene
