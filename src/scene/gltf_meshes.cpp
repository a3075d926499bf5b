// glTF triangle primitives: vertex order, triangulation, zero-area triangles and normals.
#include "scene/gltf_importer.h"

#include <algorithm>
#include <array>

namespace scene::gltf {

namespace {

using Triangle = std::array<std::uint32_t, 3>;

// Triangles of a triangle-list, -strip or -fan vertex order, as glTF orders them (spec 3.7.2.1), so
// the winding is kept.
std::vector<Triangle> triangulate(const std::vector<std::uint32_t>& order, int mode) {
    std::vector<Triangle> triangles;
    const std::size_t n = order.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        for (std::size_t i = 0; i + 2 < n; i += 3) triangles.push_back({order[i], order[i + 1], order[i + 2]});
    } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        for (std::size_t i = 0; i + 2 < n; ++i) triangles.push_back({order[i], order[i + 1 + i % 2], order[i + 2 - i % 2]});
    } else {  // fan around the first vertex
        for (std::size_t i = 1; i + 1 < n; ++i) triangles.push_back({order[i], order[i + 1], order[0]});
    }
    return triangles;
}

}  // namespace

const PrimitiveImport& Importer::primitive(int mesh_index, int primitive_index) {
    const auto key = std::make_pair(mesh_index, primitive_index);
    if (auto it = primitives_.find(key); it != primitives_.end()) return it->second;
    return primitives_[key] = build_primitive(mesh_index, primitive_index);
}

PrimitiveImport Importer::build_primitive(int mesh_index, int primitive_index) {
    const tinygltf::Primitive& prim = model_.meshes[std::size_t(mesh_index)].primitives[std::size_t(primitive_index)];
    const std::string where = indexed("meshes", mesh_index) + "." + indexed("primitives", primitive_index);
    PrimitiveImport result;

    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode < TINYGLTF_MODE_POINTS || mode > TINYGLTF_MODE_TRIANGLE_FAN)
        fail(where, "mode " + std::to_string(mode) + " is not a glTF primitive mode");
    if (mode < TINYGLTF_MODE_TRIANGLES) {
        static constexpr std::array<const char*, 4> names = {"points", "lines", "line loop", "line strip"};
        warn(where,
             std::string("skipped: mode ") + std::to_string(mode) + " (" + names[std::size_t(mode)] + ") is not triangles");
        return result;
    }
    const auto attribute = [&](const char* name) {
        const auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
    };
    const int position_accessor = attribute("POSITION");
    if (position_accessor < 0) {
        warn(where, "skipped: no POSITION attribute");
        return result;
    }
    if (!prim.targets.empty()) warn(where, "morph targets ignored (the base shape is imported)");

    auto mesh = std::make_shared<TriangleMesh>();
    const AccessorValues positions = read_accessor(position_accessor, Semantic::position, where);
    const auto& pv = positions.values;
    if (const auto bad = std::find_if(pv.begin(), pv.end(), [](double x) { return !std::isfinite(x); }); bad != pv.end())
        fail(indexed("accessors", position_accessor),
             "POSITION element " + std::to_string((bad - pv.begin()) / 3) + " is not finite (NaN or Inf)");
    // Object space as well as world space (check_coordinates): a huge vertex would otherwise
    // drop its triangles as degenerate, and leave an empty image without a word.
    if (const auto big = std::find_if(pv.begin(), pv.end(), [](double x) { return std::abs(x) > max_coordinate; });
        big != pv.end())
        fail(indexed("accessors", position_accessor), "POSITION element " + std::to_string((big - pv.begin()) / 3) + " (" +
                                                          "xyz"[(big - pv.begin()) % 3] + " = " + format_number(*big) +
                                                          ") is outside [-1e+09, 1e+09], the limit of scene coordinates");
    const std::size_t vertex_count = positions.count;
    for (std::size_t v = 0; v < vertex_count; ++v) mesh->positions.push_back(positions.vec3(v));

    // Vertex order as drawn: the index buffer, or 0..n-1.
    std::vector<std::uint32_t> order;
    if (prim.indices >= 0) {
        const AccessorValues indices = read_accessor(prim.indices, Semantic::indices, where);
        order.reserve(indices.count);
        for (std::size_t k = 0; k < indices.count; ++k) {
            const double v = indices.at(k, 0);
            if (v >= double(vertex_count))
                fail(where, "indices (" + indexed("accessors", prim.indices) + ") element " + std::to_string(k) + " is " +
                                std::to_string(std::uint64_t(v)) + ", but POSITION has " + std::to_string(vertex_count) +
                                " vertices");
            order.push_back(static_cast<std::uint32_t>(v));
        }
    } else {
        order.resize(vertex_count);
        for (std::size_t v = 0; v < vertex_count; ++v) order[v] = static_cast<std::uint32_t>(v);
    }

    if (mode == TINYGLTF_MODE_TRIANGLES && order.size() % 3 != 0)
        warn(where, "ignored the last " + std::to_string(order.size() % 3) + " vertices (not a whole triangle)");
    const std::vector<Triangle> triangles = triangulate(order, mode);

    // Zero-area triangles have no normal and draw nothing: drop them (the threshold is relative
    // so it does not depend on the model's units).
    std::size_t dropped = 0;
    for (const auto& t : triangles) {
        const glm::dvec3 a = mesh->positions[t[0]], b = mesh->positions[t[1]], c = mesh->positions[t[2]];
        const double longest2 = std::max({glm::dot(b - a, b - a), glm::dot(c - a, c - a), glm::dot(c - b, c - b)});
        const double cross_len = glm::length(glm::cross(b - a, c - a));
        if (!(cross_len > 1e-12 * longest2)) {
            ++dropped;
            continue;
        }
        mesh->indices.insert(mesh->indices.end(), t.begin(), t.end());
    }
    if (dropped > 0) warn(where, "dropped " + std::to_string(dropped) + " zero-area triangle" + (dropped == 1 ? "" : "s"));
    if (mesh->indices.empty()) {
        warn(where, "skipped: no triangles left");
        return result;
    }

    fill_normals(*mesh, attribute("NORMAL"), where);

    const int uv_accessor = attribute("TEXCOORD_0");
    if (uv_accessor >= 0) {
        const AccessorValues uvs = read_accessor(uv_accessor, Semantic::texcoord, where);
        check_count(uvs, vertex_count, "TEXCOORD_0", uv_accessor, where);
        if (!all_finite(uvs.values))
            fail(indexed("accessors", uv_accessor), "TEXCOORD_0 has a value that is not finite (NaN or Inf)");
        for (std::size_t v = 0; v < vertex_count; ++v) mesh->uvs.push_back(uvs.vec2(v));
    }

    const MaterialImport& material = material_import(prim.material, where);
    result.material = material.material;
    if (material.image >= 0) {
        if (mesh->uvs.empty())
            warn(where, indexed("materials", prim.material) +
                            " has a baseColorTexture but the primitive has no TEXCOORD_0; texture ignored");
        else
            result.texture = texture_for_image(material.image);
    }
    result.mesh = std::move(mesh);
    return result;
}

// Normals: given ones normalised, bad or missing ones computed from the faces.
void Importer::fill_normals(TriangleMesh& mesh, int normal_accessor, const std::string& where) {
    const std::size_t vertex_count = mesh.positions.size();
    std::vector<bool> needs_normal(vertex_count, true);
    mesh.normals.assign(vertex_count, glm::dvec3(0.0));
    if (normal_accessor >= 0) {
        const AccessorValues normals = read_accessor(normal_accessor, Semantic::normal, where);
        check_count(normals, vertex_count, "NORMAL", normal_accessor, where);
        for (std::size_t v = 0; v < vertex_count; ++v) {
            const glm::dvec3 n = normals.vec3(v);
            const double len = glm::length(n);
            if (std::isfinite(len) && len > 1e-12) {
                mesh.normals[v] = n / len;
                needs_normal[v] = false;
            }
        }
    }
    const std::size_t to_compute = std::size_t(std::count(needs_normal.begin(), needs_normal.end(), true));
    if (to_compute == 0) return;
    const std::size_t cancelled = compute_normals(mesh, needs_normal);
    if (normal_accessor >= 0)
        warn(where, "recomputed " + std::to_string(to_compute) + " zero-length or non-finite normal" +
                        (to_compute == 1 ? "" : "s") + " from the faces");
    if (cancelled > 0)
        warn(where, std::to_string(cancelled) + " vertex normal" + (cancelled == 1 ? "" : "s") +
                        " had cancelling faces; used the vertex's first triangle's normal");
}

// Area-weighted vertex normals for the vertices marked in `needs`: the cross product of two edges
// has twice the triangle's area as its length, so summing it weights each face by its area.
// Returns how many used vertices had face normals that cancel (they take their first face's).
std::size_t Importer::compute_normals(TriangleMesh& mesh, const std::vector<bool>& needs) {
    const std::size_t n = mesh.positions.size();
    std::vector<glm::dvec3> sum(n, glm::dvec3(0.0)), first(n, glm::dvec3(0.0));
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const std::uint32_t t[3] = {mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]};
        const glm::dvec3 p0 = mesh.positions[t[0]];
        const glm::dvec3 face = glm::cross(mesh.positions[t[1]] - p0, mesh.positions[t[2]] - p0);
        for (std::uint32_t v : t) {
            if (first[v] == glm::dvec3(0.0)) first[v] = glm::normalize(face);  // faces are non-degenerate by now
            sum[v] += face;
        }
    }
    std::size_t cancelled = 0;
    for (std::size_t v = 0; v < n; ++v) {
        if (!needs[v]) continue;
        const double len = glm::length(sum[v]);
        if (len > 1e-300 && std::isfinite(len)) {
            mesh.normals[v] = sum[v] / len;
        } else if (first[v] != glm::dvec3(0.0)) {
            mesh.normals[v] = first[v];
            ++cancelled;
        } else {
            mesh.normals[v] = glm::dvec3(0.0, 1.0, 0.0);  // no triangle uses it: never drawn
        }
    }
    return cancelled;
}

}  // namespace scene::gltf
