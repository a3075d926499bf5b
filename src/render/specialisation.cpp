#include "render/specialisation.h"

#include <algorithm>

namespace render {

Specialisation unspecialised() {
    Specialisation spec{};
    spec[SPEC_SPECULAR_MODEL] = SPECULAR_RUNTIME;
    spec[SPEC_ATTENUATION] = ATTENUATION_RUNTIME;
    spec[SPEC_FOG] = spec[SPEC_SPECULAR_TERM] = spec[SPEC_AMBIENT] = spec[SPEC_DIRECTIONAL] = 1;
    spec[SPEC_ALBEDO_TEXTURE] = spec[SPEC_ORIENTED] = 1;
    spec[SPEC_FORWARD_MODE] = FORWARD_PHONG;
    return spec;
}

Specialisation shading_specialisation(const scene::Scene& s, bool specialise) {
    if (!specialise) return unspecialised();
    Specialisation spec = unspecialised();
    spec[SPEC_SPECULAR_MODEL] = s.shading.specular == scene::SpecularModel::phong ? SPECULAR_PHONG : SPECULAR_BLINN_PHONG;
    switch (s.attenuation.model) {
        case scene::AttenuationModel::none: spec[SPEC_ATTENUATION] = ATTENUATION_NONE; break;
        case scene::AttenuationModel::inverse_square: spec[SPEC_ATTENUATION] = ATTENUATION_INVERSE_SQUARE; break;
        case scene::AttenuationModel::polynomial: spec[SPEC_ATTENUATION] = ATTENUATION_POLYNOMIAL; break;
    }
    spec[SPEC_FOG] = s.fog.enabled;
    bool any_specular = false;
    for (const scene::Object& o : s.objects)
        any_specular |= glm::any(glm::greaterThan(o.material.specular, glm::dvec3(0.0)));
    spec[SPEC_SPECULAR_TERM] = s.shading.gamma > 0.0 && any_specular;
    spec[SPEC_AMBIENT] = s.shading.alpha > 0.0 && glm::any(glm::greaterThan(s.shading.ambient, glm::dvec3(0.0)));
    spec[SPEC_DIRECTIONAL] = !s.directional_lights.empty();
    spec[SPEC_ORIENTED] = std::any_of(s.point_lights.begin(), s.point_lights.end(),
                                      [](const scene::PointLight& l) { return l.normal.has_value(); });
    spec[SPEC_ALBEDO_TEXTURE] = std::any_of(s.objects.begin(), s.objects.end(), [&](const scene::Object& o) {
        return o.albedo_texture >= 0 && size_t(o.albedo_texture) < s.textures.size();
    });
    return spec;
}

}  // namespace render
