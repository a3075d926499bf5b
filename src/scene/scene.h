// The scene as plain data: what the renderer draws and the model shades.
// Everything here is CPU-side and double precision; the GPU passes convert to float on upload.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace scene {

enum class SpecularModel { phong, blinn_phong };
enum class AttenuationModel { none, inverse_square, polynomial };

// Weights of the lecture's model. Defaults are its physically motivated form.
struct Shading {
    SpecularModel specular = SpecularModel::phong;
    double alpha = 0.31830988618379067;  // 1/pi
    double beta = 0.31830988618379067;   // 1/pi
    double gamma = 1.0;
    glm::dvec3 ambient{0.0};  // L_indirect
};

struct Attenuation {
    AttenuationModel model = AttenuationModel::inverse_square;
    double kc = 1.0, kl = 0.0, kq = 1.0;  // used by the polynomial model only
    // Accuracy target epsilon in radiance units: a point light without an explicit range gets the
    // smallest range beyond which att(r) * max(L_i) <= cutoff (scene::assign_light_ranges).
    // 0 = exact: every light reaches everywhere.
    double cutoff = 0.0;
};

struct Fog {
    bool enabled = false;
    double start = 10.0, end = 100.0;  // distances from the camera, start <= end
    glm::dvec3 color{0.5};
};

struct Material {
    glm::dvec3 albedo{0.8};    // rho
    glm::dvec3 specular{1.0};  // rho_s (white reflector by default)
    double shininess = 32.0;   // m >= 0
    // What a glTF material emits (emissiveFactor x KHR_materials_emissive_strength): not drawn,
    // but its triangles become area lights where the scene asks (gltf_area_lights).
    glm::dvec3 emission{0.0};
};

enum class MeshKind { sphere, plane, triangles };

// A triangle mesh from a file (glTF), in object space. Normals are per vertex and unit length;
// uvs are empty when the file has none.
struct TriangleMesh {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;
    std::vector<glm::dvec2> uvs;
    std::vector<std::uint32_t> indices;  // three per triangle
};

// A reflectance texture, decoded to linear RGBA (sRGB decoded), top row first.
struct Texture {
    std::string name;
    int width = 0, height = 0;
    std::vector<float> rgba;
};

// A surface. The sphere is the unit sphere scaled by `radius`; the plane is the square
// [-size/2, size/2]^2 in the xz plane, normal +y; `triangles` is `mesh`. The transform places it.
struct Object {
    std::string name;
    MeshKind kind = MeshKind::sphere;
    std::shared_ptr<const TriangleMesh> mesh;  // kind == triangles
    std::optional<glm::dmat4> matrix;          // object-to-world; replaces translation/rotation/scale
    int albedo_texture = -1;                   // index into Scene::textures: rho = albedo x texel
    double radius = 1.0;                       // sphere
    double size = 10.0;                        // plane edge length
    int tessellation = 32;                     // sphere: segments around (rings = tessellation/2); plane: quads per edge
    glm::dvec3 translation{0.0};
    glm::dvec3 rotation_deg{0.0};  // XYZ Euler angles, applied X then Y then Z
    glm::dvec3 scale{1.0};
    Material material;
};

struct PointLight {
    glm::dvec3 position{0.0};
    glm::dvec3 color{1.0};        // L_i, colour already multiplied by intensity
    std::optional<double> range;  // beyond it the light contributes nothing; none = infinite
    bool generated = false;       // made by a LightGenerator or an AreaLight: scene.json records that instead
    // An oriented emitter (a sample of an area light): it emits L_i max(normal . w, 0) in the
    // direction w (unit, from the light), a Lambertian emitter's cosine; none = the same every way.
    // Unit length and quantised as the GPU holds it (scene::quantized_normal, area_lights.h).
    std::optional<glm::dvec3> normal;
    int area_light = -1;  // the index of the AreaLight it is a sample of (Scene::area_lights), or -1
};

struct DirectionalLight {
    glm::dvec3 direction{0.0, -1.0, 0.0};  // direction the light travels (unit length)
    glm::dvec3 color{1.0};
};

// How a generator's lights move with the scene's time t (seconds; scene/lights.h): each light has
// its own velocity from the generator's seed, a speed uniform in [0, speed).
enum class MotionKind {
    none,
    drift,  // a straight line at speed_i in a direction uniform on the sphere, reflected at the bounds
    orbit   // a circle about the bounds' vertical axis through their centre, at speed_i along it
            // (either way round): the height and the distance from the axis stay
};
struct LightMotion {
    MotionKind kind = MotionKind::none;
    double speed = 0;  // scene units per second
};

// Generates `count` point lights uniformly in the box [bounds_min, bounds_max], colours uniform in
// [color_min, color_max] (per channel), intensities uniform in [intensity_min, intensity_max]: where
// they are at time 0; `motion` says where they are later.
struct LightGenerator {
    int count = 0;
    std::uint64_t seed = 1;
    glm::dvec3 bounds_min{-5.0, 0.5, -5.0};
    glm::dvec3 bounds_max{5.0, 3.0, 5.0};
    glm::dvec3 color_min{0.2};
    glm::dvec3 color_max{1.0};
    double intensity_min = 1.0;
    double intensity_max = 1.0;
    LightMotion motion;
};

enum class AreaShape { quad, disc, sphere, triangle };

// An emitter of constant radiance L_e, lit into the scene as `samples` oriented point lights
// (scene/area_lights.h), its exact light the integral over its surface (model/area_light.h).
// Quads, triangles and discs emit from one side (that of `normal`), spheres outwards everywhere.
struct AreaLight {
    AreaShape shape = AreaShape::quad;
    glm::dvec3 center{0.0};
    // quad: its edges, corners at center +- u/2 +- v/2; triangle: corners center, center + u,
    // center + v
    glm::dvec3 u{1.0, 0.0, 0.0}, v{0.0, 0.0, 1.0};
    glm::dvec3 normal{0.0, -1.0, 0.0};  // quad, triangle: unit(u x v); disc: as given (unit)
    double radius = 0.5;                // disc, sphere
    glm::dvec3 radiance{1.0};           // L_e: colour x intensity
    int samples = 64;                   // point lights, each 1/samples of its area
    std::uint64_t seed = 1;
};

struct Camera {
    glm::dvec3 position{0.0, 3.0, 8.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    double fov_y_deg = 45.0;
    double near_plane = 0.1;
    double far_plane = 100.0;
};

// Scene::tree_min_lights unless a file or a flag says otherwise: measured in render/tree_fallback.h.
inline constexpr int default_tree_min_lights = 2048;

struct Scene {
    std::string source;  // file the scene came from ("<default>" for the embedded one)
    int width = 640, height = 360;
    // color.png's exposure (image.exposure), which a render output's scene.json records so that
    // `render --scene DIR/scene.json` makes the same preview; none: the command's own default.
    std::optional<double> exposure;
    // The instant rendered, in seconds: where the moving generators' lights are (LightMotion).
    double time = 0;
    glm::dvec3 background{0.0};
    Camera camera;
    Shading shading;
    Attenuation attenuation;
    // deferred-tree's per-pixel bound E, a setting of that method rather than of the lighting: each
    // pixel proves its error at most E x its exact radiance, or takes every light (docs/methods.md).
    // Read from and written to the file's "attenuation" object, where scene files have it.
    double tree_error = 0.05;
    // Below this many point lights deferred-tree shades with deferred-naive's passes, every light
    // exactly, where a cut costs more than it saves (render/tree_fallback.h); 0: it always cuts.
    // Read from and written to "attenuation" with tree_error.
    int tree_min_lights = default_tree_min_lights;
    Fog fog;
    std::vector<Object> objects;
    std::vector<PointLight> point_lights;  // explicit lights from the file
    std::vector<DirectionalLight> directional_lights;
    std::vector<LightGenerator> light_generators;  // expanded by scene::expand_light_generators
    std::vector<AreaLight> area_lights;            // sampled by scene::expand_area_lights
    std::vector<Texture> textures;
    std::vector<std::string> warnings;  // repairs made while loading (one line each), for the user
    std::vector<std::string> files;     // every file it was read from: the scene file, a glTF, their buffers
};

}  // namespace scene
