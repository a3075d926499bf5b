// glTF import: every feature on small assets the test writes itself (.gltf + .bin, .gltf with data
// URIs, .glb), and every kind of bad input, which must end in one line naming the file and element.
#include <gtest/gtest.h>

#include "gpu_test_support.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "model/area_light.h"
#include "scene/area_lights.h"
#include "scene/camera.h"
#include "scene/gltf_import.h"
#include "scene/scene_error.h"

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int UBYTE = 5121, USHORT = 5123, UINT = 5125, FLOAT = 5126;
constexpr double tol = 1e-12;

void write_bytes(const fs::path& path, const void* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(size));
    ASSERT_TRUE(out.good()) << path;
}

using test_support::read_bytes;

std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const std::uint32_t n = (std::uint32_t(bytes[i]) << 16) |
                                (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                                (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0);
        out += alphabet[(n >> 18) & 63];
        out += alphabet[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? alphabet[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? alphabet[n & 63] : '=';
    }
    return out;
}

// A 2x2 RGBA PNG, top row first, encoded by stb_image_write.
std::vector<unsigned char> png_2x2(const std::vector<unsigned char>& rgba) {
    std::vector<unsigned char> png;
    auto append = [](void* context, void* data, int size) {
        auto* out = static_cast<std::vector<unsigned char>*>(context);
        out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
    };
    EXPECT_NE(stbi_write_png_to_func(append, &png, 2, 2, 4, rgba.data(), 2 * 4), 0);
    return png;
}

enum class Form { external_bin, data_uri, glb };

// A small glTF asset under construction: the JSON document and its one binary buffer.
struct GltfBuilder {
    Json doc = {{"asset", {{"version", "2.0"}}}};
    std::vector<unsigned char> bin;

    int push(const char* array, Json value) {
        doc[array].push_back(std::move(value));
        return int(doc[array].size()) - 1;
    }

    // Appends bytes (4-byte aligned, as accessors need) as a new bufferView; returns its index.
    int view(const void* data, std::size_t size, std::size_t stride = 0) {
        while (bin.size() % 4 != 0) bin.push_back(0);
        Json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
        if (stride != 0) v["byteStride"] = stride;
        const auto* p = static_cast<const unsigned char*>(data);
        bin.insert(bin.end(), p, p + size);
        return push("bufferViews", v);
    }
    template <typename T>
    int view(const std::vector<T>& values, std::size_t stride = 0) {
        return view(values.data(), values.size() * sizeof(T), stride);
    }

    int accessor(int view_index, int component_type, std::size_t count, const char* type, std::size_t offset = 0,
                 bool normalized = false) {
        Json a = {{"componentType", component_type}, {"count", count}, {"type", type}};
        if (view_index >= 0) a["bufferView"] = view_index;
        if (offset != 0) a["byteOffset"] = offset;
        if (normalized) a["normalized"] = true;
        return push("accessors", a);
    }
    // A sparse substitution on accessor `target`: `indices` (of componentType `index_type`) get `values`.
    template <typename I>
    void sparse(int target, const std::vector<I>& indices, int index_type, const std::vector<float>& values) {
        const int index_view = view(indices);
        const int value_view = view(values);
        doc["accessors"][target]["sparse"] = {{"count", indices.size()},
                                              {"indices", {{"bufferView", index_view}, {"componentType", index_type}}},
                                              {"values", {{"bufferView", value_view}}}};
    }

    int vec3s(const std::vector<float>& v) { return accessor(view(v), FLOAT, v.size() / 3, "VEC3"); }
    int vec2s(const std::vector<float>& v) { return accessor(view(v), FLOAT, v.size() / 2, "VEC2"); }
    int indices(const std::vector<std::uint16_t>& v) { return accessor(view(v), USHORT, v.size(), "SCALAR"); }

    // A triangle primitive: the POSITION accessor first, then the indices accessor (if any).
    Json primitive(const std::vector<float>& positions, const std::vector<std::uint16_t>& index_list = {}) {
        Json p = {{"attributes", {{"POSITION", vec3s(positions)}}}};
        if (!index_list.empty()) p["indices"] = indices(index_list);
        return p;
    }

    int mesh(const std::vector<Json>& primitives) { return push("meshes", {{"primitives", primitives}}); }
    int node(Json n) { return push("nodes", std::move(n)); }
    void scene(const std::vector<int>& roots) {
        doc["scenes"] = Json::array({{{"nodes", roots}}});
        doc["scene"] = 0;
    }
    // One node holding one mesh of these primitives, as the whole scene.
    void single_mesh(const std::vector<Json>& primitives) { scene({node({{"mesh", mesh(primitives)}})}); }

    // Writes `dir/stem.gltf` (with `stem.bin` or a data URI) or `dir/stem.glb`; returns the path.
    std::string write(const fs::path& dir, const std::string& stem, Form form) const {
        Json d = doc;
        if (!bin.empty()) {
            Json buffer = {{"byteLength", bin.size()}};
            if (form == Form::external_bin) {
                buffer["uri"] = stem + ".bin";
                write_bytes(dir / (stem + ".bin"), bin.data(), bin.size());
            } else if (form == Form::data_uri) {
                buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
            }
            d["buffers"] = Json::array({buffer});
        }
        if (form != Form::glb) {
            const std::string text = d.dump(2);
            const fs::path path = dir / (stem + ".gltf");
            write_bytes(path, text.data(), text.size());
            return path.string();
        }
        // GLB: 12-byte header, then the JSON chunk (padded with spaces) and the BIN chunk (zeros).
        std::string json = d.dump();
        while (json.size() % 4 != 0) json += ' ';
        std::vector<unsigned char> chunk = bin;
        while (chunk.size() % 4 != 0) chunk.push_back(0);
        std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
        auto u32 = [&](std::uint32_t v) {
            unsigned char b[4];
            std::memcpy(b, &v, 4);
            out.insert(out.end(), b, b + 4);
        };
        u32(2);
        u32(std::uint32_t(12 + 8 + json.size() + (chunk.empty() ? 0 : 8 + chunk.size())));
        u32(std::uint32_t(json.size()));
        u32(0x4E4F534Au);  // "JSON"
        out.insert(out.end(), json.begin(), json.end());
        if (!chunk.empty()) {
            u32(std::uint32_t(chunk.size()));
            u32(0x004E4942u);  // "BIN\0"
            out.insert(out.end(), chunk.begin(), chunk.end());
        }
        const fs::path path = dir / (stem + ".glb");
        write_bytes(path, out.data(), out.size());
        return path.string();
    }
};

Json triangles(int position, int indices = -1) {
    Json p = {{"attributes", {{"POSITION", position}}}};
    if (indices >= 0) p["indices"] = indices;
    return p;
}

// Unit square in the xy plane, facing +z: 4 vertices, 2 triangles.
const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<std::uint16_t> quad_indices = {0, 1, 2, 0, 2, 3};

void expect_near(const glm::dvec3& got, const glm::dvec3& want, double eps = 1e-9) {
    EXPECT_NEAR(got.x, want.x, eps);
    EXPECT_NEAR(got.y, want.y, eps);
    EXPECT_NEAR(got.z, want.z, eps);
}

glm::dvec3 world_vertex(const scene::Object& object, std::size_t v) {
    return glm::dvec3(*object.matrix * glm::dvec4(object.mesh->positions[v], 1.0));
}

bool has_warning(const scene::GltfImport& import, const std::string& line) {
    for (const std::string& w : import.warnings)
        if (w == line) return true;
    return false;
}

std::string all_warnings(const scene::GltfImport& import) {
    std::string s;
    for (const std::string& w : import.warnings) s += "\n  " + w;
    return s;
}

// The SceneError importing `path` gives ("" and a test failure if none).
std::string error_of(const std::string& path) {
    try {
        scene::import_gltf(path);
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no SceneError for " << path;
    return {};
}

// Imports `path` expecting a SceneError that is one line, starts "PATH: ELEMENT: " and mentions `problem`.
::testing::AssertionResult fails_with(const std::string& path, const std::string& element, const std::string& problem) {
    const std::string msg = error_of(path);
    const std::string prefix = path + ": " + element + (element.empty() ? "" : ": ");
    if (msg.rfind(prefix, 0) != 0)
        return ::testing::AssertionFailure() << "\"" << msg << "\" does not start with \"" << prefix << "\"";
    if (msg.find(problem) == std::string::npos)
        return ::testing::AssertionFailure() << "\"" << msg << "\" does not mention \"" << problem << "\"";
    if (msg.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "\"" << msg << "\" is not one line";
    return ::testing::AssertionSuccess() << msg;
}

class GltfImportTest : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        dir = fs::temp_directory_path() / ("shadelab_gltf_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    std::string write(const GltfBuilder& b, Form form = Form::data_uri, const std::string& stem = "model") const {
        return b.write(dir, stem, form);
    }
    fs::path dir;
};

// ---- features -----------------------------------------------------------------------------------

TEST_F(GltfImportTest, HierarchyComposesMatrixAndTrs) {
    GltfBuilder b;
    const int mesh = b.mesh({b.primitive({1, 0, 0, 0, 1, 0, 0, 0, 1})});
    const double h = std::sqrt(0.5);
    // Parent: 90 degrees about z (x -> y, y -> -x), then translated by (10, 0, 0); column-major.
    b.node({{"matrix", {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 10, 0, 0, 1}}, {"children", {1}}});
    // Child: T (0, 2, 0) * R (90 degrees about y: x -> -z) * S 2.
    b.node({{"translation", {0, 2, 0}}, {"rotation", {0, h, 0, h}}, {"scale", {2, 2, 2}}, {"mesh", mesh}});
    b.node({{"translation", {0, 0, 5}}, {"mesh", mesh}});  // a second instance of the same mesh
    b.scene({0, 2});
    const std::string path = write(b);

    const scene::GltfImport g = scene::import_gltf(path);
    ASSERT_EQ(g.objects.size(), 2u);
    const scene::Object& child = g.objects[0];
    EXPECT_EQ(child.kind, scene::MeshKind::triangles);
    ASSERT_TRUE(child.matrix.has_value());
    // (1,0,0) -S-> (2,0,0) -R-> (0,0,-2) -T-> (0,2,-2) -parent-> (-2,0,-2) + (10,0,0)
    expect_near(world_vertex(child, 0), {8, 0, -2});
    expect_near(world_vertex(child, 1), {6, 0, 0});
    expect_near(world_vertex(child, 2), {8, 2, 0});
    expect_near(world_vertex(g.objects[1], 0), {1, 0, 5});
    EXPECT_EQ(g.objects[0].mesh, g.objects[1].mesh) << "instances share one TriangleMesh";
    expect_near(g.bounds_min, {0, 0, -2});
    expect_near(g.bounds_max, {8, 2, 6});
    EXPECT_TRUE(g.warnings.empty()) << all_warnings(g);
}

TEST_F(GltfImportTest, IndexedAndNonIndexedPrimitives) {
    GltfBuilder b;
    const int quad_positions = b.vec3s(quad);
    b.single_mesh({triangles(quad_positions, b.indices(quad_indices)), b.primitive({0, 0, 1, 1, 0, 1, 0, 1, 1})});
    const scene::GltfImport g = scene::import_gltf(write(b));
    ASSERT_EQ(g.objects.size(), 2u);
    EXPECT_EQ(g.objects[0].mesh->indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
    EXPECT_EQ(g.objects[0].mesh->positions.size(), 4u);
    EXPECT_EQ(g.objects[1].mesh->indices, (std::vector<std::uint32_t>{0, 1, 2}));
    expect_near(g.objects[1].mesh->positions[1], {1, 0, 1});
}

TEST_F(GltfImportTest, InterleavedAttributesUseByteStride) {
    GltfBuilder b;
    // position, normal, uv per vertex: 32 bytes
    const std::vector<float> vertices = {0, 0, 0, 0, 0, 1, 0.0f, 0.5f,  //
                                         2, 0, 0, 0, 0, 1, 1.0f, 0.5f,  //
                                         0, 2, 0, 0, 0, 1, 0.0f, 0.0f};
    const int v = b.view(vertices, 32);
    Json prim = {{"attributes",
                  {{"POSITION", b.accessor(v, FLOAT, 3, "VEC3", 0)},
                   {"NORMAL", b.accessor(v, FLOAT, 3, "VEC3", 12)},
                   {"TEXCOORD_0", b.accessor(v, FLOAT, 3, "VEC2", 24)}}}};
    b.single_mesh({prim});
    const scene::GltfImport g = scene::import_gltf(write(b, Form::external_bin));
    ASSERT_EQ(g.objects.size(), 1u);
    const scene::TriangleMesh& m = *g.objects[0].mesh;
    expect_near(m.positions[1], {2, 0, 0});
    expect_near(m.positions[2], {0, 2, 0});
    for (const auto& n : m.normals) expect_near(n, {0, 0, 1});
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_EQ(m.uvs[0], glm::dvec2(0.0, 0.5));
    EXPECT_EQ(m.uvs[1], glm::dvec2(1.0, 0.5));
    EXPECT_EQ(m.uvs[2], glm::dvec2(0.0, 0.0));
}

TEST_F(GltfImportTest, SparseAccessorSubstitutesOnBaseAndOnZeros) {
    GltfBuilder b;
    // POSITION: base triangle, vertex 2 replaced by (0, 3, 0).
    const int base = b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    const int position = b.accessor(base, FLOAT, 3, "VEC3");
    b.sparse(position, std::vector<std::uint32_t>{2}, UINT, {0, 3, 0});
    // TEXCOORD_0: no bufferView (zeros), elements 0 and 2 substituted; UNSIGNED_BYTE sparse indices.
    const int uv = b.accessor(-1, FLOAT, 3, "VEC2");
    b.sparse(uv, std::vector<std::uint8_t>{0, 2}, UBYTE, {0.25f, 0.5f, 0.75f, 1.0f});
    b.single_mesh({{{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv}}}}});
    const scene::GltfImport g = scene::import_gltf(write(b));
    ASSERT_EQ(g.objects.size(), 1u);
    const scene::TriangleMesh& m = *g.objects[0].mesh;
    expect_near(m.positions[0], {0, 0, 0});
    expect_near(m.positions[1], {1, 0, 0});
    expect_near(m.positions[2], {0, 3, 0});
    ASSERT_EQ(m.uvs.size(), 3u);
    EXPECT_EQ(m.uvs[0], glm::dvec2(0.25, 0.5));
    EXPECT_EQ(m.uvs[1], glm::dvec2(0.0, 0.0));
    EXPECT_EQ(m.uvs[2], glm::dvec2(0.75, 1.0));
}

TEST_F(GltfImportTest, NormalizedIntegerTexcoords) {
    GltfBuilder b;
    const int position = b.vec3s({0, 0, 0, 1, 0, 0, 0, 1, 0});
    // Vertex attributes are 4-byte aligned, so two-byte elements get byteStride 4.
    const int view8 = b.view(std::vector<std::uint8_t>{0, 255, 0, 0, 51, 102, 0, 0, 255, 0, 0, 0}, 4);
    const int uv8 = b.accessor(view8, UBYTE, 3, "VEC2", 0, true);
    const int uv16 =
        b.accessor(b.view(std::vector<std::uint16_t>{0, 65535, 13107, 26214, 65535, 0}), USHORT, 3, "VEC2", 0, true);
    b.single_mesh({{{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv8}}}},
                   {{"attributes", {{"POSITION", position}, {"TEXCOORD_0", uv16}}}}});
    const scene::GltfImport g = scene::import_gltf(write(b));
    ASSERT_EQ(g.objects.size(), 2u);
    for (const scene::Object& o : g.objects) {
        ASSERT_EQ(o.mesh->uvs.size(), 3u);
        EXPECT_NEAR(o.mesh->uvs[0].x, 0.0, tol);
        EXPECT_NEAR(o.mesh->uvs[0].y, 1.0, tol);
        EXPECT_NEAR(o.mesh->uvs[1].x, 0.2, tol);
        EXPECT_NEAR(o.mesh->uvs[1].y, 0.4, tol);
        EXPECT_NEAR(o.mesh->uvs[2].x, 1.0, tol);
        EXPECT_NEAR(o.mesh->uvs[2].y, 0.0, tol);
    }
}

TEST_F(GltfImportTest, NonTriangleModesSkippedStripsAndFansTriangulated) {
    GltfBuilder b;
    Json lines = b.primitive({0, 0, 0, 1, 0, 0});
    lines["mode"] = 1;
    Json strip = b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0});
    strip["mode"] = 5;
    Json fan = b.primitive(quad);
    fan["mode"] = 6;
    b.single_mesh({lines, strip, fan});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    EXPECT_TRUE(has_warning(g, path + ": meshes[0].primitives[0]: skipped: mode 1 (lines) is not triangles"))
        << all_warnings(g);
    ASSERT_EQ(g.objects.size(), 2u);
    EXPECT_EQ(g.objects[0].mesh->indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2}));  // strip keeps its winding
    EXPECT_EQ(g.objects[1].mesh->indices, (std::vector<std::uint32_t>{1, 2, 0, 2, 3, 0}));  // fan around vertex 0
    for (const scene::Object& o : g.objects)
        for (const auto& n : o.mesh->normals) expect_near(n, {0, 0, 1});
}

TEST_F(GltfImportTest, MissingNormalsAreTheFaceNormalOfAFlatQuad) {
    GltfBuilder b;
    // A quad tilted about x, whose face normal is (0, 0.6, 0.8).
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 1, 0.8f, -0.6f, 0, 0.8f, -0.6f}, quad_indices)});
    const scene::GltfImport g = scene::import_gltf(write(b));
    ASSERT_EQ(g.objects.size(), 1u);
    ASSERT_EQ(g.objects[0].mesh->normals.size(), 4u);
    for (const auto& n : g.objects[0].mesh->normals) expect_near(n, {0, 0.6, 0.8}, 1e-7);  // float input
    EXPECT_TRUE(g.warnings.empty()) << all_warnings(g);
}

TEST_F(GltfImportTest, BaseColorFactorAndSrgbTexture) {
    // Row 0: (0, 10, 64, 255) (128, 188, 255, 128); row 1: (255, 0, 0, 0) (254, 254, 254, 255).
    const std::vector<unsigned char> pixels = {0, 10, 64, 255, 128, 188, 255, 128, 255, 0, 0, 0, 254, 254, 254, 255};
    const std::vector<float> expected = {0.0f,
                                         0.003035269835488375f,
                                         0.05126945837404324f,
                                         1.0f,
                                         0.21586050011389926f,
                                         0.5028864580325687f,
                                         1.0f,
                                         0.5019607843137255f,
                                         1.0f,
                                         0.0f,
                                         0.0f,
                                         0.0f,
                                         0.9911020971138298f,
                                         0.9911020971138298f,
                                         0.9911020971138298f,
                                         1.0f};
    const std::vector<unsigned char> png = png_2x2(pixels);
    for (const Form form : {Form::data_uri, Form::glb}) {
        GltfBuilder b;
        Json prim = b.primitive(quad, quad_indices);
        prim["attributes"]["TEXCOORD_0"] = b.vec2s({0, 1, 1, 1, 1, 0, 0, 0});
        prim["material"] = 0;
        b.push("materials", {{"pbrMetallicRoughness",
                              {{"baseColorFactor", {0.5, 2.0, -1.0, 1.0}},
                               {"metallicFactor", 0.0},
                               {"baseColorTexture", {{"index", 0}}}}}});
        b.push("textures", {{"source", 0}});
        if (form == Form::glb)
            b.push("images", {{"bufferView", b.view(png)}, {"mimeType", "image/png"}});
        else
            b.push("images", {{"uri", "data:image/png;base64," + base64(png)}});
        b.single_mesh({prim});
        const scene::GltfImport g = scene::import_gltf(write(b, form));
        ASSERT_EQ(g.objects.size(), 1u);
        const scene::Object& o = g.objects[0];
        EXPECT_EQ(o.material.albedo, glm::dvec3(0.5, 1.0, 0.0)) << "clamped to [0, 1]";
        EXPECT_EQ(o.material.specular, glm::dvec3(0.04)) << "a dielectric's specular reflectance";
        ASSERT_EQ(o.albedo_texture, 0);
        ASSERT_EQ(g.textures.size(), 1u);
        const scene::Texture& t = g.textures[0];
        EXPECT_EQ(t.width, 2);
        EXPECT_EQ(t.height, 2);
        ASSERT_EQ(t.rgba.size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(t.rgba[i], expected[i], 1e-6) << "component " << i;
        ASSERT_EQ(o.mesh->uvs.size(), 4u);
        EXPECT_EQ(o.mesh->uvs[2], glm::dvec2(1.0, 0.0));
        EXPECT_TRUE(g.warnings.empty()) << all_warnings(g);
    }
}

TEST_F(GltfImportTest, RoughnessMapsToShininessAndExtrasWin) {
    EXPECT_EQ(scene::shininess_from_roughness(1.0), 0.0);
    EXPECT_NEAR(scene::shininess_from_roughness(0.5), 30.0, 1e-12);  // alpha = 0.25: 2/0.0625 - 2
    EXPECT_NEAR(scene::shininess_from_roughness(0.2), 1248.0, 1e-9);
    EXPECT_EQ(scene::shininess_from_roughness(0.0), 10000.0);
    EXPECT_EQ(scene::shininess_from_roughness(0.01), 10000.0);  // clamped

    GltfBuilder b;
    const int position = b.vec3s({0, 0, 0, 1, 0, 0, 0, 1, 0});
    b.push("materials", {{"pbrMetallicRoughness", {{"roughnessFactor", 0.5}, {"metallicFactor", 0.0}}}});
    b.push("materials", {{"pbrMetallicRoughness", {{"roughnessFactor", 0.5}}},
                         {"extras", {{"shininess", 77.5}, {"specular", {0.1, 0.2, 0.3}}}}});
    b.push("materials", Json::object());  // glTF defaults: white, metallic 1, roughness 1
    std::vector<Json> prims;
    for (int m = 0; m < 3; ++m) {
        prims.push_back(triangles(position));
        prims.back()["material"] = m;
    }
    prims.push_back(triangles(position));  // no material at all
    b.single_mesh(prims);
    const scene::GltfImport g = scene::import_gltf(write(b));
    ASSERT_EQ(g.objects.size(), 4u);
    EXPECT_NEAR(g.objects[0].material.shininess, 30.0, 1e-12);
    EXPECT_EQ(g.objects[0].material.albedo, glm::dvec3(1.0));     // dielectric: all diffuse
    EXPECT_EQ(g.objects[0].material.specular, glm::dvec3(0.04));  // and 4% specular
    EXPECT_EQ(g.objects[1].material.shininess, 77.5);
    EXPECT_EQ(g.objects[1].material.specular, glm::dvec3(0.1, 0.2, 0.3));
    for (int i : {2, 3}) {  // a rough white metal: no diffuse term, a white uniform specular one
        EXPECT_EQ(g.objects[i].material.shininess, 0.0);
        EXPECT_EQ(g.objects[i].material.albedo, glm::dvec3(0.0));
        EXPECT_EQ(g.objects[i].material.specular, glm::dvec3(1.0));
        EXPECT_EQ(g.objects[i].albedo_texture, -1);
    }
}

// Found by the fuzz test: each factor finite, the product 6e308 is not.
TEST_F(GltfImportTest, LightColourTimesIntensityBeyondTheSceneLimitFails) {
    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"color", {1e308, 0.9, 0.8}}, {"intensity", 6}}};
    b.scene({b.node({{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}})});
    EXPECT_TRUE(fails_with(write(b), "KHR_lights_punctual.lights[0]", "color * intensity must be <= 1e+12"));
}

// Found by the fuzz test: tinygltf threw std::out_of_range on a GLB whose buffer has byteLength 0.
TEST_F(GltfImportTest, ZeroByteLengthBufferFails) {
    std::string json = R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 0}]})";
    while (json.size() % 4 != 0) json += ' ';
    std::vector<unsigned char> glb = {'g', 'l', 'T', 'F'};
    auto u32 = [&](std::uint32_t v) {
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        glb.insert(glb.end(), b, b + 4);
    };
    u32(2);
    u32(std::uint32_t(12 + 8 + json.size() + 8 + 4));
    u32(std::uint32_t(json.size()));
    u32(0x4E4F534Au);  // "JSON"
    glb.insert(glb.end(), json.begin(), json.end());
    u32(4);
    u32(0x004E4942u);  // "BIN\0", 4 bytes that the buffer does not use
    u32(0);
    const std::string path = (dir / "zero.glb").string();
    write_bytes(path, glb.data(), glb.size());
    EXPECT_TRUE(fails_with(path, "buffers[0]", "byteLength must be >= 1"));
}

TEST_F(GltfImportTest, PunctualLights) {
    GltfBuilder b;
    b.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    b.doc["extensions"]["KHR_lights_punctual"]["lights"] = {
        {{"type", "point"}, {"color", {1.0, 0.5, 0.25}}, {"intensity", 4.0}, {"range", 12.0}},
        {{"type", "directional"}, {"intensity", 3.0}},
        {{"type", "spot"}, {"spot", {{"outerConeAngle", 0.5}}}},
        {{"type", "point"}, {"intensity", 2.0}},
    };
    const auto light = [](int i) { return Json{{"KHR_lights_punctual", {{"light", i}}}}; };
    const double h = std::sqrt(0.5);
    b.node({{"translation", {10, 0, 0}}, {"children", {1}}});
    b.node({{"translation", {1, 2, 3}}, {"extensions", light(0)}});
    b.node({{"rotation", {-h, 0, 0, h}}, {"translation", {5, 5, 5}}, {"extensions", light(1)}});  // -z turned to -y
    b.node({{"translation", {0, 7, 0}}, {"extensions", light(2)}});
    b.node({{"extensions", light(3)}});
    b.scene({0, 2, 3, 4});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);

    ASSERT_EQ(g.point_lights.size(), 3u);
    expect_near(g.point_lights[0].position, {11, 2, 3});
    expect_near(g.point_lights[0].color, {4, 2, 1});
    ASSERT_TRUE(g.point_lights[0].range.has_value());
    EXPECT_EQ(*g.point_lights[0].range, 12.0);
    expect_near(g.point_lights[1].position, {0, 7, 0});  // the spot light
    expect_near(g.point_lights[1].color, {1, 1, 1});
    expect_near(g.point_lights[2].color, {2, 2, 2});
    EXPECT_FALSE(g.point_lights[2].range.has_value());
    ASSERT_EQ(g.directional_lights.size(), 1u);
    expect_near(g.directional_lights[0].direction, {0, -1, 0});
    expect_near(g.directional_lights[0].color, {3, 3, 3});
    EXPECT_TRUE(
        has_warning(g, path + ": KHR_lights_punctual.lights[2]: spot light imported as a point light (cone ignored)"))
        << all_warnings(g);
}

TEST_F(GltfImportTest, FirstPerspectiveCamera) {
    GltfBuilder b;
    b.push("cameras",
           {{"type", "orthographic"}, {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}});
    b.push("cameras", {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.5}}}});  // infinite far
    b.push("cameras", {{"type", "perspective"}, {"perspective", {{"yfov", 0.3}, {"znear", 1.0}, {"zfar", 50.0}}}});
    const double h = std::sqrt(0.5);
    b.node({{"camera", 0}});
    b.node({{"camera", 1}, {"translation", {0, 1, 5}}, {"rotation", {0, h, 0, h}}});  // -z turned to -x
    b.node({{"camera", 2}});
    b.scene({0, 1, 2});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    ASSERT_TRUE(g.camera.has_value());
    expect_near(g.camera->position, {0, 1, 5});
    expect_near(g.camera->target, {-1, 1, 5});
    expect_near(g.camera->up, {0, 1, 0});
    EXPECT_NEAR(g.camera->fov_y_deg, 0.8 * 180.0 / M_PI, 1e-12);
    EXPECT_EQ(g.camera->near_plane, 0.5);
    EXPECT_EQ(g.camera->far_plane, 1000.0);
    EXPECT_TRUE(has_warning(
        g, path + ": cameras[0]: skipped: only perspective cameras are imported (this one is \"orthographic\")"))
        << all_warnings(g);
}

TEST_F(GltfImportTest, SameAssetFromExternalBinDataUriAndGlb) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, quad_indices)});
    for (const Form form : {Form::external_bin, Form::data_uri, Form::glb}) {
        const scene::GltfImport g = scene::import_gltf(write(b, form));
        ASSERT_EQ(g.objects.size(), 1u);
        ASSERT_EQ(g.objects[0].mesh->positions.size(), 4u);
        expect_near(g.objects[0].mesh->positions[2], {1, 1, 0});
        EXPECT_EQ(g.objects[0].mesh->indices.size(), 6u);
        expect_near(g.bounds_min, {0, 0, 0});
        expect_near(g.bounds_max, {1, 1, 0});
        EXPECT_TRUE(g.warnings.empty()) << all_warnings(g);
    }
}

// ---- repairs ------------------------------------------------------------------------------------

TEST_F(GltfImportTest, ZeroAreaTrianglesDroppedWithWarning) {
    GltfBuilder b;
    // One good triangle; a repeated index, a collinear triple, a single point.
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0}, {0, 1, 2, 0, 0, 1, 0, 1, 3, 2, 2, 2})});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    EXPECT_TRUE(has_warning(g, path + ": meshes[0].primitives[0]: dropped 3 zero-area triangles")) << all_warnings(g);
    ASSERT_EQ(g.objects.size(), 1u);
    EXPECT_EQ(g.objects[0].mesh->indices, (std::vector<std::uint32_t>{0, 1, 2}));
}

TEST_F(GltfImportTest, ZeroLengthAndNanNormalsRecomputedWithWarning) {
    GltfBuilder b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Json prim = b.primitive(quad, quad_indices);
    prim["attributes"]["NORMAL"] = b.vec3s({0, 0, 1, 0, 0, 0, nan, 0, 0, 0, 0, 2});
    b.single_mesh({prim});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    EXPECT_TRUE(
        has_warning(g, path + ": meshes[0].primitives[0]: recomputed 2 zero-length or non-finite normals from the faces"))
        << all_warnings(g);
    ASSERT_EQ(g.objects.size(), 1u);
    for (const auto& n : g.objects[0].mesh->normals) expect_near(n, {0, 0, 1});  // (0, 0, 2) normalised
}

// ---- bad input ----------------------------------------------------------------------------------

TEST_F(GltfImportTest, MissingFile) {
    const std::string path = (dir / "nothing.gltf").string();
    EXPECT_TRUE(fails_with(path, "", "cannot open glTF file"));
}

TEST_F(GltfImportTest, TruncatedGltf) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, quad_indices)});
    const std::string path = write(b);
    std::vector<unsigned char> bytes = read_bytes(path);
    bytes.resize(bytes.size() / 2);
    write_bytes(path, bytes.data(), bytes.size());
    const std::string msg = error_of(path);  // the element is where the JSON parser stopped
    EXPECT_EQ(msg.rfind(path + ": line ", 0), 0u) << msg;
    EXPECT_NE(msg.find(", column "), std::string::npos) << msg;
    EXPECT_NE(msg.find("unexpected end of input"), std::string::npos) << msg;
    EXPECT_NE(msg.find("(truncated file?)"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST_F(GltfImportTest, TruncatedGlb) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, quad_indices)});
    const std::string path = write(b, Form::glb);
    std::vector<unsigned char> bytes = read_bytes(path);
    bytes.resize(bytes.size() - 6);
    write_bytes(path, bytes.data(), bytes.size());
    EXPECT_TRUE(fails_with(path, "GLB", "truncated: the header says"));
    bytes.resize(10);
    write_bytes(path, bytes.data(), bytes.size());
    EXPECT_TRUE(fails_with(path, "GLB", "truncated: 10 bytes"));
}

TEST_F(GltfImportTest, TruncatedBin) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, quad_indices)});
    const std::string path = write(b, Form::external_bin);
    fs::resize_file(dir / "model.bin", 20);
    EXPECT_TRUE(fails_with(path, "buffers[0]", "'model.bin' has 20 bytes, byteLength says 60 (truncated?)"));
}

TEST_F(GltfImportTest, MissingBin) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, quad_indices)});
    const std::string path = write(b, Form::external_bin);
    fs::remove(dir / "model.bin");
    EXPECT_TRUE(fails_with(path, "buffers[0]", "cannot open 'model.bin'"));
}

TEST_F(GltfImportTest, IndexOutOfRange) {
    GltfBuilder b;
    b.single_mesh({b.primitive(quad, {0, 1, 7})});
    EXPECT_TRUE(fails_with(write(b), "meshes[0].primitives[0]",
                           "indices (accessors[1]) element 2 is 7, but POSITION has 4 vertices"));
}

TEST_F(GltfImportTest, AccessorOverrunsBufferView) {
    GltfBuilder b;
    const int position = b.accessor(b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}), FLOAT, 4, "VEC3");
    b.single_mesh({triangles(position)});
    EXPECT_TRUE(fails_with(write(b), "accessors[0]", "overruns bufferViews[0] (needs 48 bytes, has 36)"));
}

TEST_F(GltfImportTest, BufferViewOverrunsBuffer) {
    GltfBuilder b;
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    b.doc["bufferViews"][0]["byteOffset"] = 8;
    EXPECT_TRUE(fails_with(write(b), "bufferViews[0]", "overruns buffers[0] (needs 44 bytes, has 36)"));
}

TEST_F(GltfImportTest, StrideOverrunAndHugeCountFailCleanly) {
    GltfBuilder b;
    const int v = b.view(std::vector<float>(9, 0.0f), 16);  // 3 elements need 2 * 16 + 12 = 44 bytes
    b.single_mesh({triangles(b.accessor(v, FLOAT, 3, "VEC3"))});
    const std::string stride = write(b, Form::data_uri, "stride");
    EXPECT_TRUE(fails_with(stride, "accessors[0]", "overruns bufferViews[0] (needs 44 bytes, has 36)"));
    b.doc["accessors"][0]["count"] = std::uint64_t(1) << 62;  // must not wrap around the bounds check
    EXPECT_TRUE(fails_with(write(b, Form::data_uri, "huge"), "accessors[0]", "overruns bufferViews[0]"));
}

TEST_F(GltfImportTest, NanPosition) {
    GltfBuilder b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    b.single_mesh({b.primitive({0, 0, 0, 1, nan, 0, 0, 1, 0})});
    EXPECT_TRUE(fails_with(write(b), "accessors[0]", "POSITION element 1 is not finite"));
    GltfBuilder inf;
    inf.single_mesh({inf.primitive({0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0})});
    EXPECT_TRUE(fails_with(write(inf, Form::glb), "accessors[0]", "POSITION element 2 is not finite"));
}

TEST_F(GltfImportTest, SparseIndexOutOfRange) {
    GltfBuilder b;
    const int position = b.accessor(b.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}), FLOAT, 3, "VEC3");
    b.sparse(position, std::vector<std::uint16_t>{5}, USHORT, {0, 3, 0});
    b.single_mesh({triangles(position)});
    EXPECT_TRUE(fails_with(write(b), "accessors[0]", "sparse.indices[0] is 5, beyond count 3"));
}

TEST_F(GltfImportTest, ImageBufferViewOutsideItsBuffer) {
    GltfBuilder b;
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    const int v = b.view(png_2x2(std::vector<unsigned char>(16, 255)));
    b.doc["bufferViews"][v]["byteLength"] = 100000;  // tinygltf would read far past the buffer
    b.push("images", {{"bufferView", v}, {"mimeType", "image/png"}});
    EXPECT_TRUE(fails_with(write(b, Form::glb), "images[0]", "bufferViews[1] overruns buffers[0]"));
}

TEST_F(GltfImportTest, NodeCycle) {
    GltfBuilder b;
    b.node({{"children", {1}}});
    b.node({{"children", {0}}});
    b.scene({0});
    EXPECT_TRUE(fails_with(write(b), "nodes[0]", "is reached twice"));
}

TEST_F(GltfImportTest, UnsupportedRequiredExtension) {
    GltfBuilder b;
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    b.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    b.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    EXPECT_TRUE(fails_with(write(b), "extensionsRequired", "KHR_draco_mesh_compression is not supported"));
}

TEST_F(GltfImportTest, TinygltfErrorsAreOneLine) {
    GltfBuilder b;
    b.single_mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    b.doc["accessors"][0].erase("componentType");  // required: tinygltf's own check
    EXPECT_TRUE(fails_with(write(b), "tinygltf", "componentType"));
}

// ---- bounded input ------------------------------------------------------------------------------

TEST_F(GltfImportTest, CameraUpParallelToViewIsRepairedWithAWarning) {
    GltfBuilder b;
    b.push("cameras", {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100}}}});
    // The node's +Y is mapped onto its -Z (a flattening, sheared transform): lookAt has no side vector.
    b.node({{"camera", 0}, {"matrix", {1, 0, 0, 0, 0, 0, -1, 0, 0, 0, 1, 0, 0, 0, 5, 1}}});
    b.scene({0});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    ASSERT_TRUE(g.camera.has_value());
    EXPECT_TRUE(has_warning(g, path + ": nodes[0]: the camera's up (the node's +Y) is parallel to its view direction (-Z); "
                                      "used world +Y as up"))
        << all_warnings(g);
    const glm::dmat4 view = scene::view_matrix(*g.camera);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) EXPECT_TRUE(std::isfinite(view[c][r])) << c << "," << r;
}

TEST_F(GltfImportTest, NearPlaneThatDropsTheSceneWarns) {
    GltfBuilder b;
    b.push("cameras", {{"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 1e-7}, {"zfar", 100}}}});
    b.node({{"camera", 0}});
    b.scene({0});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    EXPECT_TRUE(
        has_warning(g, path + ": cameras[0]: perspective.znear: near 1e-07 with far 100 draws nothing beyond about 3.36 "
                              "from the camera (the float depth buffer rounds it to the far plane); a near of at "
                              "least 2.98e-06 avoids it"))
        << all_warnings(g);
}

TEST_F(GltfImportTest, CoordinatesHaveTheSceneFileLimits) {
    GltfBuilder huge;
    huge.single_mesh({huge.primitive({0, 0, 0, 3e38f, 0, 0, 0, 1, 0})});
    EXPECT_TRUE(fails_with(write(huge, Form::data_uri, "huge"), "accessors[0]",
                           "POSITION element 1 (x = 3.0000000054977558e+38) is outside [-1e+09, 1e+09], the limit of scene "
                           "coordinates"));
    GltfBuilder far;
    const int mesh = far.mesh({far.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    far.scene({far.node({{"mesh", mesh}, {"translation", {0, 1e300, 0}}})});
    EXPECT_TRUE(fails_with(write(far, Form::data_uri, "far"), "nodes[0]", "vertex 0 1e+300 (world y) is outside"));
    GltfBuilder light;
    light.doc["extensionsUsed"] = {"KHR_lights_punctual"};
    light.doc["extensions"]["KHR_lights_punctual"]["lights"] = Json::array({Json{{"type", "point"}, {"intensity", 1e38}}});
    light.scene({light.node({{"extensions", Json{{"KHR_lights_punctual", {{"light", 0}}}}}})});
    EXPECT_TRUE(fails_with(write(light, Form::data_uri, "light"), "KHR_lights_punctual.lights[0]",
                           "color * intensity must be <= 1e+12, as in scene files (got 1e+38)"));
}

TEST_F(GltfImportTest, NoSceneAndUnreachableCycleWarn) {
    GltfBuilder b;
    const int mesh = b.mesh({b.primitive({0, 0, 0, 1, 0, 0, 0, 1, 0})});
    b.node({{"mesh", mesh}});     // a root: imported
    b.node({{"children", {2}}});  // 1 -> 2 -> 1: no root reaches them
    b.node({{"children", {1}}, {"mesh", mesh}});
    const std::string path = write(b);
    const scene::GltfImport g = scene::import_gltf(path);
    EXPECT_EQ(g.objects.size(), 1u);
    EXPECT_TRUE(has_warning(g, path + ": scenes: the file has no scene; imported every node without a parent"))
        << all_warnings(g);
    EXPECT_TRUE(has_warning(g, path + ": nodes[1]: not imported, nor any node of its cycle: the nodes are each other's "
                                      "children, so none is a root"))
        << all_warnings(g);
}

TEST_F(GltfImportTest, AccessorsAreDecodedWithinTheMemoryBudget) {
    GltfBuilder b;
    b.single_mesh({triangles(b.accessor(-1, FLOAT, std::size_t(1) << 20, "VEC3"))});  // 1 KB of JSON, 48 MiB decoded
    const std::string path = write(b);
    const scene::MemoryBudget budget{16ull << 20, "--max-memory 16M"};
    try {
        scene::import_gltf(path, budget);
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(std::string(e.what()), path +
                                             ": accessors[0]: count 1048576 would take about 48 MiB decoded, more than "
                                             "the memory budget of 16 MiB (--max-memory 16M)");
    }
    EXPECT_NO_THROW(scene::import_gltf(path));  // within the default budget (zeros: no triangles, a warning)
}

}  // namespace

namespace {

// An emissive material's triangles become area lights where the scene file asks: samples shared
// by area, one-sided along the winding's normal, radiance emissiveFactor x emissiveStrength.
TEST_F(GltfImportTest, EmissiveTrianglesBecomeAreaLightsWhenAsked) {
    GltfBuilder b;
    // A floor (no emission) and, above it, a 2 x 1 panel facing down (emissive).
    const std::vector<float> panel = {0, 2, 0, 2, 2, 0, 2, 2, 1, 0, 2, 1};
    Json emissive_primitive = b.primitive(panel, quad_indices);
    emissive_primitive["material"] =
        b.push("materials", {{"emissiveFactor", {1.0, 0.5, 0.25}},
                             {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 8.0}}}}}});
    b.doc["extensionsUsed"] = {"KHR_materials_emissive_strength"};
    b.doc["extensionsRequired"] = {"KHR_materials_emissive_strength"};
    b.single_mesh({b.primitive(quad, quad_indices), emissive_primitive});
    const std::string gltf = write(b);
    const std::string scene_path = (dir / "lit.json").string();
    const std::string text = R"({"gltf": "model.gltf", "gltf_area_lights": 1000})";
    write_bytes(scene_path, text.data(), text.size());
    const scene::Scene s = scene::load_scene_file(scene_path);
    ASSERT_EQ(s.area_lights.size(), 2u) << "the panel's two triangles";
    for (const std::string& w : s.warnings) ADD_FAILURE() << "lit by its area lights, yet warned: " << w;
    int samples = 0;
    for (const scene::AreaLight& a : s.area_lights) {
        EXPECT_EQ(a.shape, scene::AreaShape::triangle);
        EXPECT_EQ(a.radiance, glm::dvec3(8.0, 4.0, 2.0));
        expect_near(a.normal, {0.0, -1.0, 0.0});  // (0,2,0) -> (2,2,0) -> (2,2,1): (2,0,0) x (2,0,1) down
        EXPECT_NEAR(scene::area_of(a), 1.0, 1e-9);
        samples += a.samples;
    }
    EXPECT_EQ(samples, 1000) << "shared by area: 500 each";
    // Their samples light the floor below as the integral says (Lambert for triangles).
    const scene::PreparedScene prepared = scene::prepare(s);
    const model::Surface floor{{1.0, 0.0, 0.5}, {0.0, 1.0, 0.0}, {0.5, 0.5, 0.5}, {0.0, 0.0, 0.0}, 1.0};
    scene::Scene rest = prepared.scene();
    rest.point_lights.clear();
    const glm::dvec3 exact = model::shade_with_area_lights(floor, rest, prepared.area_lights());
    const glm::dvec3 sampled = model::radiance_before_fog(floor, prepared.scene());
    EXPECT_NEAR(sampled.x, exact.x, 2e-3 * exact.x);
    EXPECT_GT(exact.x, 0.0);
    // Without the key, emission only: no lights.
    const std::string plain = R"({"gltf": "model.gltf"})";
    write_bytes(scene_path, plain.data(), plain.size());
    EXPECT_TRUE(scene::load_scene_file(scene_path).area_lights.empty());
    const std::string bad = R"({"gltf_area_lights": 10})";
    write_bytes(scene_path, bad.data(), bad.size());
    EXPECT_THROW(scene::load_scene_file(scene_path), scene::SceneError);
}

}  // namespace
