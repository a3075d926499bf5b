// The benchmark's ground truth: the exact analytic scene (no tessellation), ray-cast at pixel
// centres in double precision, then shaded with the CPU model. It shares the camera matrices and
// object transforms with the rasteriser and nothing else, so the difference between the two images
// is the tessellation and float error of the GPU path.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "model/phong.h"
#include "scene/scene.h"

namespace model {

// One pixel of the exact scene: the surface the camera ray through the pixel centre hits first,
// or none (background).
struct RayHit {
    bool hit = false;
    Surface surface{};
    double distance = 0;  // from the camera position to surface.position, along the ray
};

// Casts one ray per pixel centre (x + 0.5, y + 0.5), row-major, top row first (pixel (0, 0) is the
// top-left, as in the rasterised image), from the camera position through every object's exact
// surface: spheres as ellipsoids under non-uniform scale, planes as the finite square (edges
// included). Nearest hit wins; on a tie the earlier object, as with the rasteriser's LESS test.
// The normal is the exact one, transformed as world_mesh() transforms the mesh normals
// (inverse transpose, normalised): outward for spheres, object +y for planes, whichever side the
// ray comes from (there is no back-face culling; the model clamps n.l). Hits whose view depth lies
// outside [near, far] are not hits, so a sphere cut by the near plane shows its far side, like the
// rasteriser's depth clipping. Objects with a singular transform (a zero scale) are skipped, and
// so are triangle meshes (glTF): they have no surface more exact than their triangles, and the
// benchmark takes the model on the G-buffer as their truth.
// Multi-threaded over rows.
std::vector<RayHit> raycast_scene(const scene::Scene& scene);

// Shades a ray-cast image with the model: RGBA per pixel (A = 1 where hit) from model::shade,
// model::empty_pixel (background or fog colour) with A = 0 elsewhere. Lights are taken as they are
// in `scene` (generators must be expanded by the caller). `hits` must hold width * height pixels
// (std::invalid_argument otherwise). Multi-threaded over rows.
std::vector<glm::dvec4> shade_exact(const scene::Scene& scene, const std::vector<RayHit>& hits);

}  // namespace model
