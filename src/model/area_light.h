// The exact light of an area light (scene::AreaLight): the integral its point-light samples
// converge to as their number grows, in double precision. The reference "how many point lights"
// is measured against (docs/methods.md, "Area lights").
#pragma once

#include <vector>

#include "model/phong.h"
#include "scene/scene.h"

namespace model {

// A value with the estimate of its own error (per channel, absolute).
struct Estimate {
    dvec3 value{0.0};
    dvec3 error{0.0};
    long evaluations = 0;
};

// The direct light (before fog) the emitter gives the surface point s, every part at full reach:
//   integral over its surface of L_e max(n_e . w, 0) att(r) max(n.l, 0) (beta rho + gamma rho_s s^m) dA,
// w the unit direction from the emitter's point to s, l = -w. The diffuse part of a quad or
// triangle under inverse-square attenuation is Lambert's closed form (lambert_irradiance); the rest is an
// adaptive cubature over the emitter's unit square (3 x 3 Gauss-Legendre against its four
// children, from a 16 x 16 grid, splitting where they differ by more than `relative` of the
// whole, at most `budget` evaluations), whose error estimate is the sum of those differences.
// A feature narrower than the first grid's cells (a highlight of m in the thousands from a small
// emitter) can pass unseen by both: the estimate cannot see it.
Estimate area_light_radiance(const Surface& s, const scene::AreaLight& light, const scene::Scene& scene,
                             double relative = 1e-6, long budget = 400000);

// Irradiance at the point p with unit normal n from a one-sided Lambertian quad or triangle of
// radiance 1 under inverse-square attenuation: Lambert's formula, (1/2) sum over the edges of the
// polygon clipped to p's upper half-space of the edge's angle times n . the unit normal of the
// edge's plane through p (Arvo 1995). 0 where p is behind (or in) its plane, and for other shapes.
double lambert_irradiance(dvec3 p, dvec3 n, const scene::AreaLight& light);

// The model with area lights as their integrals: shade(s, scene) where scene.point_lights holds no
// area light's samples (PointLight::area_light), plus each of `area_lights`' area_light_radiance,
// before the fog. `error` receives the sum of the integrals' error estimates.
// The integrals' tolerance and budget default to what an image's reference needs: 1e-4 of the
// light's part, 20 000 evaluations a light.
dvec3 shade_with_area_lights(const Surface& s, const scene::Scene& scene, const std::vector<scene::AreaLight>& area_lights,
                             dvec3* error = nullptr, double relative = 1e-4, long budget = 20000);

}  // namespace model
