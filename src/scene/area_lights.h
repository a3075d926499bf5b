// Area lights as numerous point lights (the lecture: "Area light sources ... would have to be
// represented with numerous point light sources"): each emitter becomes `samples` oriented point
// lights, one in each of `samples` strata of equal area, each carrying L_e x area / samples.
#pragma once

#include <cstdint>
#include <vector>

#include "scene/scene.h"

namespace scene {

// The emitter's area: |u x v|, pi r^2, 4 pi r^2, |u x v| / 2.
double area_of(const AreaLight& light);

// The emitter's point and its unit normal (a sphere's outwards) at (s, t) of the unit square,
// under the area-preserving map sample_area_light samples: its Jacobian is area_of(light).
void emitter_point(const AreaLight& light, double s, double t, glm::dvec3& position, glm::dvec3& normal);

// Its lights, deterministic from its seed. The emitter's surface is the image of the unit square
// under an area-preserving map (the quad's bilinear one, the disc's (sqrt(s) r, 2 pi t), the
// sphere's Archimedes map z = 1 - 2 s, the triangle's a + sqrt(s) ((1 - t) u + t v)), and the
// square is cut into `samples` cells of area 1 / samples: round(sqrt(samples)) rows of
// near-square cells, each with one point, jittered within it. The lights face the emitter's normal (a sphere's: outwards), quantised.
std::vector<PointLight> sample_area_light(const AreaLight& light);

// The triangles of `objects` whose material emits (Material::emission: a glTF's emissive parts)
// as one-sided area lights of that radiance, facing their winding's normal, with `samples` point
// lights shared among them by area (at least one each).
std::vector<AreaLight> emissive_area_lights(const std::vector<Object>& objects, int samples);

// Appends every area light's samples to scene.point_lights (PointLight::generated, with the
// light's index in PointLight::area_light) and clears
// scene.area_lights; what scene::prepare does with them.
void expand_area_lights(Scene& scene);

// Quantises (quantized_normal) every point light's normal, so that the CPU model and the GPU shade
// one emitter; what scene::prepare does first. The loader quantises too; this holds it for scenes
// made in code. (An area light keeps its exact normal: its samples' are quantised as they are made.)
void quantize_normals(Scene& scene);

// Unit normals as the light buffer holds them: octahedral, NORMAL_CODE_STEPS steps per axis
// (shaders/shared.h), within 0.008 degrees of the input. A light's normal is quantised when the
// light is made, so that the CPU model and the GPU shade the same emitter.
inline constexpr std::uint32_t normal_code_steps = 32000;
std::uint32_t normal_code(glm::dvec3 unit_normal);
glm::dvec3 decode_normal(std::uint32_t code);
inline glm::dvec3 quantized_normal(glm::dvec3 unit_normal) { return decode_normal(normal_code(unit_normal)); }

}  // namespace scene
