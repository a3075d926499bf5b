// What a G-buffer held, read back to the host: the input of the reference method and of the tests.
#pragma once

#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace render {

// The G-buffer as the lighting pass read it, decoded to float (RGBA per pixel, row-major, top row first).
// Positions are relative to `origin`, the camera: the GPU works camera-relative so that float
// keeps its precision where the camera looks, however far the scene is from the world origin.
struct GBufferContents {
    int width = 0, height = 0;
    glm::dvec3 origin{0.0};           // world position of the G-buffer's (0, 0, 0)
    std::vector<glm::vec4> position;  // xyz relative to origin, w = coverage
    std::vector<glm::vec4> normal;    // xyz, w = shininess
    std::vector<glm::vec4> albedo;    // rgb
    std::vector<glm::vec4> specular;  // rgb

    glm::dvec3 world_position(size_t pixel) const { return origin + glm::dvec3(position[pixel]); }
};

}  // namespace render
