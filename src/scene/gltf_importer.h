// The glTF importer, split by concern over the files that include this (private to scene/; the
// interface is gltf_import.h): gltf_import.cpp (the file, checked before tinygltf parses it, and the
// entry point), gltf_accessors.cpp, gltf_meshes.cpp, gltf_materials.cpp (and textures),
// gltf_nodes.cpp (and the camera) and gltf_lights.cpp. Each part validates what it reads: tinygltf
// checks little, and a bad file must end in a one-line SceneError, never a crash.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>

#include "scene/gltf_import.h"
#include "scene/message_format.h"
#include "scene/scene_error.h"

namespace scene::gltf {

// The limits scene files give coordinates and radiance (scene_file.cpp, docs/scene-format.md):
// float keeps positions and their squares finite, and sums of many lights stay finite on the GPU.
constexpr double max_coordinate = 1e9;
constexpr double max_radiance = 1e12;

[[noreturn]] inline void fail(const std::string& file, const std::string& element, const std::string& problem) {
    throw SceneError(printable(file + ": " + element + ": " + problem));
}

inline std::string indexed(std::string_view array, std::int64_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

enum class Semantic { position, normal, texcoord, indices };

// An accessor decoded to doubles: `components` per element, normalisation and sparse substitution applied.
struct AccessorValues {
    std::size_t count = 0;
    int components = 0;
    std::vector<double> values;

    double at(std::size_t element, int component) const {
        return values[element * std::size_t(components) + std::size_t(component)];
    }
    glm::dvec3 vec3(std::size_t e) const { return {at(e, 0), at(e, 1), at(e, 2)}; }
    glm::dvec2 vec2(std::size_t e) const { return {at(e, 0), at(e, 1)}; }
};

inline bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

inline bool all_finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// A triangle primitive, built once and shared by every node that instances its mesh.
struct PrimitiveImport {
    std::shared_ptr<const TriangleMesh> mesh;  // null: skipped
    Material material;
    int texture = -1;  // into GltfImport::textures
};

struct MaterialImport {
    Material material;
    int image = -1;  // glTF image of the baseColorTexture, -1: none
};

class Importer {
public:
    Importer(std::string path, tinygltf::Model model, std::vector<std::string> warnings, MemoryBudget budget)
        : path_(std::move(path)), model_(std::move(model)), budget_(std::move(budget)) {
        out_.warnings = std::move(warnings);
    }
    GltfImport run();

private:
    struct Roots {
        std::vector<int> nodes;
        std::string element;  // who lists them, for messages
    };

    // gltf_import.cpp
    [[noreturn]] void fail(const std::string& element, const std::string& problem) const;
    void warn(const std::string& element, const std::string& what);

    // gltf_accessors.cpp: byte ranges and accessors
    const tinygltf::BufferView& checked_view(int view_index, const std::string& user) const;
    const unsigned char* view_bytes(int view_index, std::uint64_t offset, std::uint64_t stride, std::uint64_t count,
                                    std::uint64_t element_size, const std::string& user) const;
    AccessorValues read_accessor(int index, Semantic semantic, const std::string& user) const;
    void apply_sparse(const tinygltf::Accessor& a, const std::string& name, std::size_t component_size,
                      std::size_t element_size, AccessorValues& out) const;
    void check_count(const AccessorValues& values, std::size_t vertex_count, const char* name, int accessor,
                     const std::string& where) const;

    // gltf_meshes.cpp
    const PrimitiveImport& primitive(int mesh_index, int primitive_index);
    PrimitiveImport build_primitive(int mesh_index, int primitive_index);
    void fill_normals(TriangleMesh& mesh, int normal_accessor, const std::string& where);
    static std::size_t compute_normals(TriangleMesh& mesh, const std::vector<bool>& needs);

    // gltf_materials.cpp: materials and textures
    const MaterialImport& material_import(int index, const std::string& user);
    int texture_for_image(int image_index);

    // gltf_nodes.cpp: nodes, bounds and the camera
    Roots root_nodes() const;
    glm::dmat4 local_matrix(int index) const;
    std::vector<bool> traverse(const std::vector<int>& roots, const std::string& from);
    void import_node(int index, const glm::dmat4& world);
    void check_coordinates(const glm::dvec3& p, const std::string& element, const std::string& what) const;
    void grow_bounds(const TriangleMesh& mesh, const glm::dmat4& world, const std::string& element);
    glm::dvec3 world_axis(const glm::dmat4& world, const glm::dvec3& axis, const std::string& element,
                          const char* what) const;
    void import_camera(int index, const std::string& node_element, const glm::dmat4& world);

    // gltf_lights.cpp
    void import_light(int index, const std::string& node_element, const glm::dmat4& world);

    const std::string path_;
    const tinygltf::Model model_;
    const MemoryBudget budget_;
    GltfImport out_;
    std::map<std::pair<int, int>, PrimitiveImport> primitives_;  // (mesh, primitive)
    std::map<int, MaterialImport> materials_;
    std::map<int, int> textures_;  // glTF image -> index into out_.textures
    glm::dvec3 bounds_min_{0.0}, bounds_max_{0.0};
    bool have_bounds_ = false;
};

}  // namespace scene::gltf
