#include "model/raycast.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/parallel_rows.h"
#include "scene/camera.h"
#include "scene/meshes.h"

namespace model {
namespace {

using glm::dmat3;
using glm::dmat4;
using glm::dvec4;

// An object with its transforms computed once for all rays.
struct Placed {
    const scene::Object* object = nullptr;
    dmat4 to_world{1.0};
    dmat4 to_object{1.0};
    dmat3 normal_matrix{1.0};  // inverse transpose, as world_mesh() uses for the mesh normals
};

// Object-space hit: ray parameter t (world units: the world direction is unit length) and the point.
struct ObjectHit {
    double t = std::numeric_limits<double>::infinity();
    dvec3 point{0.0};
};

bool finite(dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::vector<Placed> place_objects(const scene::Scene& scene) {
    std::vector<Placed> placed;
    for (const scene::Object& object : scene.objects) {
        Placed p;
        p.object = &object;
        p.to_world = scene::object_to_world(object);
        const double det = glm::determinant(dmat3(p.to_world));
        if (!(std::abs(det) > 0.0) || !std::isfinite(det)) continue;  // a zero scale: no surface to hit
        p.to_object = glm::inverse(p.to_world);
        p.normal_matrix = glm::transpose(glm::inverse(dmat3(p.to_world)));
        placed.push_back(p);
    }
    return placed;
}

bool depth_in_range(double t, double cos_forward, const scene::Camera& camera) {
    const double depth = t * cos_forward;  // view-space depth, what the rasteriser clips
    return depth >= camera.near_plane && depth <= camera.far_plane;
}

// Unit sphere, object-space ray o + s * u (u unit). The discriminant is formed as r^2 - |perp|^2
// (the ray's closest approach), which keeps its precision for grazing rays, and the roots use the
// form that never subtracts nearly equal numbers (Ray Tracing Gems, ch. 7).
// `scale` = |object-space direction| per world unit, so s / scale is the world parameter.
ObjectHit hit_sphere(dvec3 o, dvec3 u, double scale, double cos_forward, const scene::Camera& camera) {
    const double b = -glm::dot(o, u);
    const dvec3 perp = o + b * u;
    const double disc = 1.0 - glm::dot(perp, perp);
    if (!(disc >= 0.0)) return {};  // miss (or NaN from a degenerate ray)
    const double c = glm::dot(o, o) - 1.0;
    const double q = b + std::copysign(std::sqrt(disc), b);
    // q = 0 only when b = 0 and disc = 0, and then c = 0: a double root at the origin.
    double s0 = q != 0.0 ? c / q : 0.0;
    double s1 = q;
    if (s0 > s1) std::swap(s0, s1);
    for (double s : {s0, s1}) {
        const double t = s / scale;
        if (depth_in_range(t, cos_forward, camera)) return {t, o + s * u};
    }
    return {};
}

// The square |x|, |z| <= 1/2 of the object's y = 0 plane. A ray parallel to the plane (d.y = 0,
// including one lying in it) never crosses it: a miss, not 0/0.
ObjectHit hit_plane(dvec3 o, dvec3 d, double cos_forward, const scene::Camera& camera) {
    if (d.y == 0.0) return {};
    const double t = -o.y / d.y;  // object and world parameters agree: d is not normalised here
    if (!std::isfinite(t) || !depth_in_range(t, cos_forward, camera)) return {};
    const dvec3 p = o + t * d;
    if (!(std::abs(p.x) <= 0.5 && std::abs(p.z) <= 0.5)) return {};
    return {t, dvec3(p.x, 0.0, p.z)};
}

}  // namespace

std::vector<RayHit> raycast_scene(const scene::Scene& scene) {
    const int w = std::max(scene.width, 0), h = std::max(scene.height, 0);
    std::vector<RayHit> hits(size_t(w) * h);
    if (w == 0 || h == 0) return hits;

    const scene::Camera& camera = scene.camera;
    const dmat4 view = scene::view_matrix(camera);
    const dmat4 inv_view_proj = glm::inverse(scene::projection_matrix(camera, w, h) * view);
    // The camera looks down -z of view space; this is that axis in the world.
    const dvec3 forward = -dvec3(view[0][2], view[1][2], view[2][2]);
    const std::vector<Placed> placed = place_objects(scene);

    const auto unproject = [&](double x_ndc, double y_ndc, double z_ndc) {
        const dvec4 p = inv_view_proj * dvec4(x_ndc, y_ndc, z_ndc, 1.0);
        return dvec3(p) / p.w;
    };

    for_each_row(h, [&](int y) {
        const double y_ndc = 2.0 * (y + 0.5) / h - 1.0;  // Vulkan NDC: y down, like the framebuffer
        for (int x = 0; x < w; ++x) {
            const double x_ndc = 2.0 * (x + 0.5) / w - 1.0;
            // The pixel's ray: through its centre on the near and far planes, from the camera.
            const dvec3 d = glm::normalize(unproject(x_ndc, y_ndc, 1.0) - unproject(x_ndc, y_ndc, 0.0));
            if (!finite(d)) continue;  // degenerate camera: nothing is seen
            const double cos_forward = glm::dot(d, forward);

            ObjectHit best;
            const Placed* best_object = nullptr;
            for (const Placed& p : placed) {
                if (p.object->kind == scene::MeshKind::triangles) continue;  // no exact surface: see raycast.h
                const dvec3 o = dvec3(p.to_object * dvec4(camera.position, 1.0));
                const dvec3 d_object = dmat3(p.to_object) * d;
                ObjectHit candidate;
                if (p.object->kind == scene::MeshKind::sphere) {
                    const double scale = glm::length(d_object);
                    candidate = hit_sphere(o, d_object / scale, scale, cos_forward, camera);
                } else {
                    candidate = hit_plane(o, d_object, cos_forward, camera);
                }
                if (candidate.t < best.t) {
                    best = candidate;
                    best_object = &p;
                }
            }
            if (!best_object) continue;

            const bool sphere = best_object->object->kind == scene::MeshKind::sphere;
            // Snap onto the exact surface (the ray point is off it by rounding).
            const dvec3 object_point = sphere ? glm::normalize(best.point) : best.point;
            const dvec3 object_normal = sphere ? object_point : dvec3(0.0, 1.0, 0.0);
            const scene::Material& m = best_object->object->material;
            RayHit& hit = hits[size_t(y) * w + x];
            hit.hit = true;
            hit.surface.position = dvec3(best_object->to_world * dvec4(object_point, 1.0));
            hit.surface.normal = glm::normalize(best_object->normal_matrix * object_normal);
            hit.surface.albedo = m.albedo;
            hit.surface.specular = m.specular;
            hit.surface.shininess = m.shininess;
            hit.distance = glm::length(hit.surface.position - camera.position);
        }
    });
    return hits;
}

std::vector<glm::dvec4> shade_exact(const scene::Scene& scene, const std::vector<RayHit>& hits) {
    const int w = std::max(scene.width, 0), h = std::max(scene.height, 0);
    if (hits.size() != size_t(w) * h) throw std::invalid_argument("shade_exact: hits do not match the scene's image size");
    std::vector<glm::dvec4> out(hits.size());
    const dvec3 empty = empty_pixel(scene);
    for_each_row(h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            out[i] = hits[i].hit ? dvec4(shade(hits[i].surface, scene), 1.0) : dvec4(empty, 0.0);
        }
    });
    return out;
}

}  // namespace model
