// The Phong illumination model on the CPU, in double precision: the oracle every GPU path is
// checked against. Written from the lecture (Teschner, "Computer Graphics: Shading") with the edge
// conventions of docs/model.md; it shares no code with shaders/phong.glsl on purpose.
#pragma once

#include <optional>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace model {

using glm::dvec3;

struct Surface {
    dvec3 position;
    dvec3 normal;      // need not be unit length: normalised here; zero length = no direct light
    dvec3 albedo;      // rho
    dvec3 specular;    // rho_s
    double shininess;  // m >= 0
};

// Same value as shaders/shared.h MIN_LIGHT_DISTANCE: how close a light may come before 1/r^2 is capped.
inline constexpr double min_light_distance = 1e-4;

// x^m with the convention x^0 = 1 for every x >= 0.
double power(double x, double m);

// The attenuation factor at distance r (r clamped below to min_light_distance).
double attenuation(const scene::Attenuation& att, double r);

// KHR_lights_punctual window, 1 without a range.
double range_window(double r, std::optional<double> range);

// An oriented light's emission towards w (unit, from the light): max(normal.w, 0), Lambert's cosine.
double emitter_cosine(dvec3 normal, dvec3 w);

// r = 2 (l.n) n - l, for unit l and n.
dvec3 reflection(dvec3 l, dvec3 n);

// h = (l + v) / |l + v|; none where l + v = 0.
std::optional<dvec3> half_vector(dvec3 l, dvec3 v);

// max(n.l, 0) (beta rho + gamma rho_s s^m) times `radiance` (att * L_i), for unit n, l, v.
dvec3 direct(const Surface& s, dvec3 n, dvec3 v, dvec3 l, dvec3 radiance, const scene::Shading& shading);

// alpha rho (x) L_indirect.
dvec3 ambient(const Surface& s, const scene::Shading& shading);

// f(d) of linear fog: 1 = clear, 0 = all fog.
double fog_visibility(const scene::Fog& fog, double d);

// L_cam of docs/model.md before fog, for camera position `camera`, every light of `scene`
// (generators and area lights must already be expanded: scene::prepare).
dvec3 radiance_before_fog(const Surface& s, const scene::Scene& scene);

// The full model: L' = f L_cam + (1 - f) c_fog.
dvec3 shade(const Surface& s, const scene::Scene& scene);

// What a pixel with no surface shows: the background, or the fog colour when fog is on.
dvec3 empty_pixel(const scene::Scene& scene);

}  // namespace model
