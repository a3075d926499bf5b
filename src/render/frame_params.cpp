#include "render/frame_params.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/camera.h"

namespace render {

// `origin` goes into the matrix in double, before the one rounding to float.
shared::FrameParams make_frame_params(const scene::Scene& s, uint32_t light_count, glm::dvec3 origin) {
    shared::FrameParams f{};
    f.view_proj = glm::mat4(scene::projection_matrix(s.camera, s.width, s.height) * scene::view_matrix(s.camera) *
                            glm::translate(glm::dmat4(1.0), origin));
    f.camera_position = glm::vec4(glm::vec3(s.camera.position - origin), 1.0f);
    f.ambient = glm::vec4(glm::vec3(s.shading.ambient), 0.0f);
    f.weights = glm::vec4(float(s.shading.alpha), float(s.shading.beta), float(s.shading.gamma), 0.0f);
    f.attenuation = glm::vec4(float(s.attenuation.kc), float(s.attenuation.kl), float(s.attenuation.kq), 0.0f);
    f.fog_color = glm::vec4(glm::vec3(s.fog.color), 0.0f);
    f.fog_range = glm::vec4(float(s.fog.start), float(s.fog.end), 0.0f, 0.0f);
    f.background = glm::vec4(glm::vec3(s.background), 0.0f);
    const uint32_t specular = s.shading.specular == scene::SpecularModel::phong ? SPECULAR_PHONG : SPECULAR_BLINN_PHONG;
    uint32_t attenuation = ATTENUATION_NONE;
    if (s.attenuation.model == scene::AttenuationModel::inverse_square) attenuation = ATTENUATION_INVERSE_SQUARE;
    if (s.attenuation.model == scene::AttenuationModel::polynomial) attenuation = ATTENUATION_POLYNOMIAL;
    f.modes = glm::uvec4(specular, attenuation, s.fog.enabled ? 1u : 0u, light_count);
    const bool oriented = std::any_of(s.point_lights.begin(), s.point_lights.end(),
                                      [](const scene::PointLight& l) { return l.normal.has_value(); });
    f.extent = glm::uvec4(uint32_t(s.width), uint32_t(s.height), oriented ? 1u : 0u, 0u);
    f.far_field = glm::vec4(float(s.tree_error), 0.0f, 0.0f, 0.0f);
    return f;
}

}  // namespace render
