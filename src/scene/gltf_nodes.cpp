// glTF nodes: the root nodes, local and world transforms, the hierarchy walk, bounds and the camera.
#include "scene/gltf_importer.h"

#include <algorithm>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/camera.h"

namespace scene::gltf {

// The scene's root nodes: the default scene, else the first, else every node without a parent.
Importer::Roots Importer::root_nodes() const {
    if (model_.defaultScene >= 0 && std::size_t(model_.defaultScene) >= model_.scenes.size())
        fail("scene", indexed("scenes", model_.defaultScene) + " does not exist");
    if (!model_.scenes.empty()) {
        const int s = std::max(model_.defaultScene, 0);
        return {model_.scenes[std::size_t(s)].nodes, indexed("scenes", s)};
    }
    std::vector<bool> is_child(model_.nodes.size(), false);
    for (const tinygltf::Node& node : model_.nodes)
        for (int c : node.children)
            if (c >= 0 && std::size_t(c) < is_child.size()) is_child[std::size_t(c)] = true;
    Roots roots{{}, "nodes"};
    for (std::size_t i = 0; i < model_.nodes.size(); ++i)
        if (!is_child[i]) roots.nodes.push_back(int(i));
    return roots;
}

glm::dmat4 Importer::local_matrix(int index) const {
    const tinygltf::Node& node = model_.nodes[std::size_t(index)];
    const std::string element = indexed("nodes", index);
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16 || !all_finite(node.matrix)) fail(element, "matrix must be 16 finite numbers");
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[std::size_t(c * 4 + r)];  // both column-major
        return m;
    }
    const auto vec = [&](const std::vector<double>& v, std::size_t size, const char* name) {
        if (!v.empty() && (v.size() != size || !all_finite(v)))
            fail(element, std::string(name) + " must be " + std::to_string(size) + " finite numbers");
        return !v.empty();
    };
    glm::dmat4 m(1.0);
    if (vec(node.translation, 3, "translation"))
        m = glm::translate(m, glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    if (vec(node.rotation, 4, "rotation")) {
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // glTF: x, y, z, w
        const double len = glm::length(q);
        if (!(len > 1e-12)) fail(element, "rotation is a zero quaternion");
        m *= glm::mat4_cast(q / len);  // normalised: exporters round unit quaternions
    }
    if (vec(node.scale, 3, "scale")) m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    return m;
}

// Depth first with an explicit stack, so a deep or cyclic hierarchy cannot overflow the C++ stack.
// Returns which nodes were reached.
std::vector<bool> Importer::traverse(const std::vector<int>& roots, const std::string& from) {
    struct Pending {
        int node;
        glm::dmat4 parent;
        std::string from;
    };
    std::vector<Pending> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::dmat4(1.0), from});
    std::vector<bool> seen(model_.nodes.size(), false);
    while (!stack.empty()) {
        Pending p = std::move(stack.back());
        stack.pop_back();
        if (p.node < 0 || std::size_t(p.node) >= model_.nodes.size())
            fail(p.from, "refers to " + indexed("nodes", p.node) + ", which does not exist");
        const std::string element = indexed("nodes", p.node);
        if (seen[std::size_t(p.node)]) fail(element, "is reached twice (a cycle, or a node with two parents)");
        seen[std::size_t(p.node)] = true;
        const glm::dmat4 world = p.parent * local_matrix(p.node);
        if (!all_finite(world)) fail(element, "world transform is not finite");
        import_node(p.node, world);
        const auto& children = model_.nodes[std::size_t(p.node)].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back({*it, world, element});
    }
    return seen;
}

void Importer::import_node(int index, const glm::dmat4& world) {
    const tinygltf::Node& node = model_.nodes[std::size_t(index)];
    const std::string element = indexed("nodes", index);
    if (node.mesh >= 0) {
        if (std::size_t(node.mesh) >= model_.meshes.size()) fail(element, indexed("meshes", node.mesh) + " does not exist");
        if (node.skin >= 0) warn(element, "skin ignored (the mesh is imported unskinned)");
        const tinygltf::Mesh& mesh = model_.meshes[std::size_t(node.mesh)];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const PrimitiveImport& prim = primitive(node.mesh, int(p));
            if (!prim.mesh) continue;
            Object object;
            object.name = node.name.empty() ? element : node.name;
            if (mesh.primitives.size() > 1) object.name += "/" + indexed("primitives", std::int64_t(p));
            object.kind = MeshKind::triangles;
            object.mesh = prim.mesh;
            object.matrix = world;
            object.material = prim.material;
            object.albedo_texture = prim.texture;
            grow_bounds(*prim.mesh, world, element);
            out_.objects.push_back(std::move(object));
        }
    }
    if (node.camera >= 0) import_camera(node.camera, element, world);
    if (const auto ext = node.extensions.find("KHR_lights_punctual"); ext != node.extensions.end()) {
        const tinygltf::Value& v = ext->second;
        if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsInt())
            fail(element, "extensions.KHR_lights_punctual.light must be an integer");
        import_light(v.Get("light").GetNumberAsInt(), element, world);
    }
}

// World coordinates within +-1e9, as scene files have them: float keeps them, and their
// squares, finite (3e38 positions or a 1e300 translation would render an empty image).
void Importer::check_coordinates(const glm::dvec3& p, const std::string& element, const std::string& what) const {
    for (int i = 0; i < 3; ++i)
        if (!(std::abs(p[i]) <= max_coordinate))
            fail(element, what + " " + format_number(p[i]) + " (world " + "xyz"[i] +
                              ") is outside [-1e+09, 1e+09], the limit of scene coordinates");
}

void Importer::grow_bounds(const TriangleMesh& mesh, const glm::dmat4& world, const std::string& element) {
    for (std::uint32_t v : mesh.indices) {
        const glm::dvec3 p = glm::dvec3(world * glm::dvec4(mesh.positions[v], 1.0));
        check_coordinates(p, element, "vertex " + std::to_string(v));
        bounds_min_ = have_bounds_ ? glm::min(bounds_min_, p) : p;
        bounds_max_ = have_bounds_ ? glm::max(bounds_max_, p) : p;
        have_bounds_ = true;
    }
}

// A node's -Z (or +Y) in world space, unit length; fails on a singular transform.
glm::dvec3 Importer::world_axis(const glm::dmat4& world, const glm::dvec3& axis, const std::string& element,
                                const char* what) const {
    const glm::dvec3 d = glm::dmat3(world) * axis;
    const double len = glm::length(d);
    if (!(len > 1e-12) || !std::isfinite(len)) fail(element, std::string(what) + " is degenerate (singular transform)");
    return d / len;
}

void Importer::import_camera(int index, const std::string& node_element, const glm::dmat4& world) {
    if (out_.camera) return;  // the first perspective camera wins
    if (std::size_t(index) >= model_.cameras.size()) fail(node_element, indexed("cameras", index) + " does not exist");
    const tinygltf::Camera& cam = model_.cameras[std::size_t(index)];
    const std::string element = indexed("cameras", index);
    if (cam.type != "perspective") {
        warn(element, "skipped: only perspective cameras are imported (this one is \"" + cam.type + "\")");
        return;
    }
    const tinygltf::PerspectiveCamera& p = cam.perspective;
    if (!std::isfinite(p.yfov) || p.yfov <= 0.0 || p.yfov >= glm::pi<double>())
        fail(element, "perspective.yfov must be in (0, pi) radians");
    if (!std::isfinite(p.znear) || p.znear <= 0.0) fail(element, "perspective.znear must be a finite number > 0");
    const double far_plane = p.zfar == 0.0 ? 1000.0 : p.zfar;  // tinygltf: 0 = absent = infinite
    if (!std::isfinite(far_plane) || far_plane <= p.znear)
        fail(element, "perspective.zfar must be greater than znear" +
                          std::string(p.zfar == 0.0 ? " (infinite zfar becomes 1000)" : ""));

    if (far_plane > max_coordinate) fail(element, "perspective.zfar must be <= 1e+09 (got " + format_number(p.zfar) + ")");

    Camera c;
    c.position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    check_coordinates(c.position, node_element, "camera position");
    const glm::dvec3 dir = world_axis(world, glm::dvec3(0.0, 0.0, -1.0), node_element, "camera direction");
    c.target = c.position + dir;
    c.up = world_axis(world, glm::dvec3(0.0, 1.0, 0.0), node_element, "camera up");
    // lookAt needs a side vector cross(dir, up): a transform that maps the node's +Y onto its
    // -Z (a shear, or a flattening scale) leaves none, and the view matrix would be NaN.
    if (glm::length(glm::cross(dir, c.up)) < 1e-6) {
        const bool vertical = std::abs(dir.y) > 0.9;
        c.up = vertical ? glm::dvec3(0.0, 0.0, -1.0) : glm::dvec3(0.0, 1.0, 0.0);
        warn(node_element,
             std::string("the camera's up (the node's +Y) is parallel to its view direction (-Z); used world ") +
                 (vertical ? "-Z" : "+Y") + " as up");
    }
    c.fov_y_deg = glm::degrees(p.yfov);
    c.near_plane = p.znear;
    c.far_plane = far_plane;
    if (const std::string w = depth_range_warning(c); !w.empty()) warn(element, "perspective.znear: " + w);
    out_.camera = c;
}

}  // namespace scene::gltf
