// glTF 2.0 import (.gltf with external or data-URI buffers, or .glb) through tinygltf: triangle
// meshes with base-colour textures, KHR_lights_punctual lights and the first perspective camera,
// as plain scene data for the Phong renderer.
//
// How glTF maps onto the Phong model:
// - Nodes: those of the default scene (else scenes[0], else every node without a parent), world =
//   parent * local (matrix, or T * R * S). Each (node, triangle primitive) becomes an Object whose
//   matrix is the node's world matrix; nodes instancing one mesh share its TriangleMesh.
// - phong_material(): with base = baseColorFactor.rgb (clamped to [0, 1]) and metallic =
//   metallicFactor, albedo rho = base (1 - metallic) and specular rho_s = mix(0.04, base, metallic):
//   a dielectric reflects 4% specularly (the usual F0), a metal tints its highlight and has no
//   diffuse term. baseColorTexture (sRGB) is decoded to linear RGBA and multiplies rho (not rho_s).
//   emissiveFactor (clamped to [0, 1]) x KHR_materials_emissive_strength becomes
//   Material::emission, which a scene file's gltf_area_lights turns into area lights.
//   The other PBR inputs (metallic-roughness texture, normal maps, emissive textures) are ignored.
// - shininess m = shininess_from_roughness(roughnessFactor); material extras {"shininess": m} win,
//   and extras {"specular": [r, g, b]} (each in [0, 1]) replace rho_s.
// - A primitive without a material gets glTF's default material: white, roughness 1 (so m = 0).
// - uvs are TEXCOORD_0 as glTF stores them: (0, 0) is the top-left corner of the image, which is
//   Texture row 0 (textures are stored top row first).
// - Lights: colour x intensity as given (glTF's candela / lux are taken as radiance units), range
//   when given; point lights sit at the node's origin, directional lights travel along the node's
//   -Z. Spot lights become point lights (cone ignored, with a warning).
// - Camera: the first perspective camera in the node hierarchy (depth first, in scene order); it
//   looks along the node's -Z with up +Y; yfov becomes fov_y_deg; an infinite zfar becomes 1000;
//   aspectRatio is ignored (the render size decides).
//
// Repairs and skips, each reported as one warning line "FILE: ELEMENT: what":
// - modes 0-3 (points, lines) are skipped; strips (5) and fans (6) are triangulated (no warning).
// - zero-area triangles (|cross| <= 1e-12 x longest edge^2, in object space) are dropped.
// - zero-length or NaN/Inf normals are recomputed from the faces. Missing normals are computed the
//   same way without a warning: area-weighted vertex normals (glTF suggests flat normals; smooth
//   ones keep the mesh indexed, and equal the face normal on flat parts). A vertex whose face
//   normals cancel takes its first triangle's normal; a vertex no triangle uses gets +Y.
// - a trailing index count that is not a whole triangle is ignored; roughness is clamped to [0, 1].
// - skins and morph targets are ignored (base pose); KHR_texture_transform is ignored.
// - a camera whose up (+Y) is parallel to its view (-Z) gets world +Y (or -Z) as up; a znear that
//   leaves the float depth buffer almost no range is kept, with a warning (camera.h).
// - without scenes, every node without a parent is imported, with a warning; so are nodes in a
//   cycle that no such root reaches (skipped).
// Anything else that is wrong (unreadable/truncated files, indices or accessors out of range,
// NaN/Inf positions, unsupported required extensions) throws SceneError; so do the limits scene
// files have (positions in object and world space within +-1e9, zfar <= 1e9, a light's colour x
// intensity <= 1e12), and a file, its buffers or a decoded accessor beyond the memory budget.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "scene/scene_budget.h"

namespace scene {

struct GltfImport {
    std::vector<Object> objects;           // one per (node, triangle primitive), matrix = node's world matrix
    std::vector<Texture> textures;         // referenced by Object::albedo_texture (indices into this vector)
    std::vector<PointLight> point_lights;  // KHR_lights_punctual point (and spot) lights
    std::vector<DirectionalLight> directional_lights;
    std::optional<Camera> camera;                 // the first perspective camera found in the node hierarchy
    std::vector<std::string> warnings;            // one line each: "FILE: ELEMENT: what was repaired or skipped"
    glm::dvec3 bounds_min{0.0}, bounds_max{0.0};  // world-space bounds of all imported triangles (0 if none)
    std::vector<std::string> files;               // the file, then the buffers and images it named by URI
};

// Loads a .gltf or .glb file (recognised by its content, not its extension). Throws SceneError,
// one line naming the file and the glTF element, for anything it cannot repair, and for a file,
// its buffers or a decoded accessor larger than `budget`.
GltfImport import_gltf(const std::string& path, const MemoryBudget& budget = {});

// The Phong material of a metallic-roughness material (see the mapping above).
Material phong_material(glm::dvec3 base_color, double metallic, double roughness);

// Phong shininess for a metallic-roughness roughness r: the Blinn-Phong exponent whose lobe matches
// a GGX/Beckmann lobe of width alpha = r^2, m = 2 / alpha^2 - 2 (Walter et al. 2007), clamped to
// [0, 10000]. r = 1 gives 0 (a uniform lobe), r = 0 gives 10000 (a mirror, within the clamp).
double shininess_from_roughness(double roughness);

}  // namespace scene
