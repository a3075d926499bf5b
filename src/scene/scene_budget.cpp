#include "scene/scene_budget.h"

#include <unistd.h>
#include <algorithm>
#include <fstream>
#include <set>
#include <string>

#include "scene/message_format.h"
#include "scene/saturating.h"
#include "scene/scene_error.h"
#include "shared.h"

namespace scene {
namespace {

// Bytes per element, from what the code allocates at its peak (each figure says where).
// A point light: the generated vector and scene.point_lights (64 B each, 2x while a vector grows),
// the renderer's copy of the scene, the GPU light (32 B, on the host and in the buffer), and its
// entry in scene.json (an explicit light's; a generator's lights are recorded as the generator),
// which dominates: 1e7 lights were measured at a 16.7 GB peak. Plus its share of the light tree:
// two 64 B nodes and a 128 B spread per leaf, up to two leaves a light (padded to a power of two),
// 512 B, counted twice: built in the device's memory where the host sees it (lavapipe), else in a
// staging buffer beside the device's copy (gpu::create_filled_buffer).
constexpr std::uint64_t bytes_per_light = 1700 + 1024;
// A drawn vertex: the upload's Vertex (32 B) and the vertex buffer (32 B); an index: 4 + 4 B.
constexpr std::uint64_t bytes_per_vertex = 64, bytes_per_index = 8;
// The one object being converted at a time: its mesh and its world-space copy (double).
constexpr std::uint64_t bytes_per_transient_vertex = 2 * 64, bytes_per_transient_index = 2 * 4;
// A glTF mesh held by the scene (double positions, normals, uvs; shared by its instances).
constexpr std::uint64_t bytes_per_mesh_vertex = 64, bytes_per_mesh_index = 4;
// A texel: RGBA float in the scene and in the renderer's copy, the RGBA16F staging and image.
constexpr std::uint64_t bytes_per_texel = 16 + 16 + 8 + 8;
// A pixel: the G-buffer (52 B), the lit image (16), their readbacks (64), the decoded G-buffer
// (64) and colour (16), with room for the EXR channels written after the GPU images are freed.
constexpr std::uint64_t bytes_per_pixel = 256;

struct MeshSize {
    std::uint64_t vertices = 0, indices = 0;
};

// The sizes make_uv_sphere and make_plane_grid produce, without building the mesh.
MeshSize mesh_size(const Object& o) {
    switch (o.kind) {
        case MeshKind::sphere: {
            const std::uint64_t segments = std::uint64_t(std::max(o.tessellation, 3));
            const std::uint64_t rings = std::max<std::uint64_t>(segments / 2, 2);
            return {(rings + 1) * (segments + 1), 3 * segments * (2 * rings - 2)};
        }
        case MeshKind::plane: {
            const std::uint64_t quads = std::uint64_t(std::max(o.tessellation, 1));
            return {(quads + 1) * (quads + 1), 6 * quads * quads};
        }
        case MeshKind::triangles:
            if (!o.mesh) return {};
            return {o.mesh->positions.size(), o.mesh->indices.size()};
    }
    return {};
}

std::uint64_t meminfo_available() {
    std::ifstream in("/proc/meminfo");
    for (std::string key; in >> key;) {
        std::uint64_t kib = 0;
        std::string unit;
        if (!(in >> kib >> unit)) break;
        if (key == "MemAvailable:") return kib * 1024;
    }
    return 0;
}

}  // namespace

MemoryBudget default_memory_budget() {
    if (const std::uint64_t available = meminfo_available(); available > 0)
        return {available / 2, "half the memory available; --max-memory sets it"};
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0)
        return {std::uint64_t(pages) * std::uint64_t(page) / 2, "half the physical memory; --max-memory sets it"};
    return {};
}

std::string describe(const MemoryBudget& budget) {
    return "the memory budget of " + format_bytes(budget.bytes) + " (" + budget.origin + ")";
}

std::vector<MemoryNeed> estimate_memory(const Scene& s, bool light_lists, const std::string& size_field) {
    std::vector<MemoryNeed> needs;
    const std::string file = s.source + ": ";

    std::uint64_t generated = 0;
    for (const LightGenerator& g : s.light_generators) generated += std::uint64_t(std::max(g.count, 0));
    for (const AreaLight& a : s.area_lights) generated += std::uint64_t(std::max(a.samples, 0));
    const std::uint64_t lights = s.point_lights.size() + s.directional_lights.size() + generated;
    needs.push_back({file + (generated > s.point_lights.size() ? "light_generators" : "lights"),
                     std::to_string(lights) + " lights", mul_sat(lights, bytes_per_light)});

    // Vertices: every object's share of the upload, the largest one's transient copies, and each
    // glTF mesh once.
    MemoryNeed vertices{file + "objects", "", 0};
    std::uint64_t total_vertices = 0, largest = 0, transient = 0;
    std::set<const TriangleMesh*> meshes;
    int file_objects = 0;  // scene-file objects follow the glTF file's in Scene::objects
    for (const Object& o : s.objects) {
        const MeshSize m = mesh_size(o);
        total_vertices = add_sat(total_vertices, m.vertices);
        const std::uint64_t bytes = add_sat(mul_sat(m.vertices, bytes_per_vertex), mul_sat(m.indices, bytes_per_index));
        vertices.bytes = add_sat(vertices.bytes, bytes);
        transient = std::max(transient, add_sat(mul_sat(m.vertices, bytes_per_transient_vertex),
                                                mul_sat(m.indices, bytes_per_transient_index)));
        if (o.kind == MeshKind::triangles && meshes.insert(o.mesh.get()).second)
            vertices.bytes = add_sat(vertices.bytes, add_sat(mul_sat(m.vertices, bytes_per_mesh_vertex),
                                                             mul_sat(m.indices, bytes_per_mesh_index)));
        if (bytes > largest) {
            largest = bytes;
            vertices.field = o.kind == MeshKind::triangles
                                 ? file + "glTF mesh \"" + printable(o.name) + "\""
                                 : file + "objects[" + std::to_string(file_objects) + "].tessellation";
        }
        if (o.kind != MeshKind::triangles) ++file_objects;
    }
    vertices.bytes = add_sat(vertices.bytes, transient);
    vertices.what = std::to_string(s.objects.size()) + " objects, " + std::to_string(total_vertices) + " vertices";
    needs.push_back(vertices);

    MemoryNeed textures{file + "textures", "", 0};
    std::uint64_t largest_texels = 0;
    for (const Texture& t : s.textures) {
        const std::uint64_t texels = std::uint64_t(t.width) * std::uint64_t(t.height);
        textures.bytes = add_sat(textures.bytes, mul_sat(texels, bytes_per_texel));
        if (texels > largest_texels) {
            largest_texels = texels;
            textures.field = file + "texture \"" + printable(t.name) + "\"";
            textures.what = std::to_string(s.textures.size()) + " textures, the largest " + std::to_string(t.width) + "x" +
                            std::to_string(t.height);
        }
    }
    needs.push_back(textures);

    const std::uint64_t pixels = std::uint64_t(std::max(s.width, 0)) * std::uint64_t(std::max(s.height, 0));
    const std::string size = std::to_string(s.width) + "x" + std::to_string(s.height);
    needs.push_back({size_field, "a " + size + " image", mul_sat(pixels, bytes_per_pixel)});

    if (light_lists) {
        // As create_tile_lists sizes it, for the method that takes more (deferred-tree's
        // CUT_POOL_PER_TILE entries per tile, deferred's POOL_LIGHTS_PER_TILE), two texels each.
        const std::uint64_t tiles =
            std::uint64_t((s.width + TILE_SIZE - 1) / TILE_SIZE) * std::uint64_t((s.height + TILE_SIZE - 1) / TILE_SIZE);
        const std::uint64_t per_tile =
            std::clamp<std::uint64_t>(lights, 1, std::max(CUT_POOL_PER_TILE, POOL_LIGHTS_PER_TILE));
        needs.push_back({size_field, "the tile light lists of a " + size + " image",
                         mul_sat(mul_sat(tiles, per_tile), sizeof(shared::GpuLight))});
    }
    return needs;
}

void check_image_size(int width, int height, const std::string& size_field) {
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width < 1 || height < 1 || width > max_image_edge || height > max_image_edge)
        throw SceneError(size_field + ": " + size + " is not in 1 ... " + std::to_string(max_image_edge) + " per edge");
    const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
    if (pixels > max_image_pixels)
        throw SceneError(size_field + ": " + size + " is " + std::to_string(pixels) + " pixels, more than the " +
                         std::to_string(max_image_pixels) + " (4096x4096) an image may have");
}

void check_scene_budget(const Scene& scene, const MemoryBudget& budget, bool light_lists, const std::string& size_field) {
    check_image_size(scene.width, scene.height, size_field);
    const std::vector<MemoryNeed> needs = estimate_memory(scene, light_lists, size_field);
    std::uint64_t total = 0;
    for (const MemoryNeed& n : needs) total = add_sat(total, n.bytes);
    if (total <= budget.bytes) return;
    const MemoryNeed& top = *std::max_element(needs.begin(), needs.end(),
                                              [](const MemoryNeed& a, const MemoryNeed& b) { return a.bytes < b.bytes; });
    throw SceneError(top.field + ": the render needs about " + format_bytes(total) + ", more than " + describe(budget) +
                     "; the largest part: " + top.what + ", about " + format_bytes(top.bytes));
}

}  // namespace scene
