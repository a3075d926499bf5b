// glTF import. tinygltf parses the JSON and loads buffers and images; everything read from them is
// validated here first (indices, byte ranges, numbers), because tinygltf checks little and a bad
// file must end in a one-line SceneError, never a crash or a silently wrong mesh.
#include "scene/gltf_import.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string_view>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "scene/camera.h"
#include "scene/json_nesting.h"
#include "scene/message_format.h"
#include "scene/saturating.h"
#include "scene/scene_file.h"

namespace scene {

Material phong_material(glm::dvec3 base_color, double metallic, double roughness) {
    Material m;
    m.albedo = base_color * (1.0 - metallic);
    m.specular = glm::mix(glm::dvec3(0.04), base_color, metallic);
    m.shininess = shininess_from_roughness(roughness);
    return m;
}

double shininess_from_roughness(double roughness) {
    const double r = std::isnan(roughness) ? 1.0 : std::clamp(roughness, 0.0, 1.0);
    const double alpha = r * r;
    if (alpha == 0.0) return 10000.0;  // the limit of 2/alpha^2, without dividing by zero
    return std::clamp(2.0 / (alpha * alpha) - 2.0, 0.0, 10000.0);
}

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

static_assert(std::endian::native == std::endian::little, "glTF buffers are little-endian and are read as they are");

// Accessors without a bufferView allocate `count` zeros: cap it so a hostile count cannot exhaust memory.
constexpr std::size_t max_unbacked_elements = std::size_t(1) << 26;

// The limits scene files give coordinates and radiance (scene_file.cpp, docs/scene-format.md):
// float keeps positions and their squares finite, and sums of many lights stay finite on the GPU.
constexpr double max_coordinate = 1e9;
constexpr double max_radiance = 1e12;

[[noreturn]] void fail(const std::string& file, const std::string& element, const std::string& problem) {
    throw SceneError(printable(file + ": " + element + ": " + problem));
}

std::string indexed(std::string_view array, std::int64_t index) {
    return std::string(array) + "[" + std::to_string(index) + "]";
}

// Bytes that `count` elements of `element_size`, `stride` apart, starting at `offset`, reach to.
std::uint64_t span_end(std::uint64_t offset, std::uint64_t stride, std::uint64_t count, std::uint64_t element_size) {
    if (count == 0) return offset;
    return add_sat(add_sat(offset, mul_sat(stride, count - 1)), element_size);
}

// tinygltf's messages span lines and may quote whole data URIs: one short line instead.
std::string one_line(std::string_view text) {
    std::string out;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(start, end - start);
        start = end + 1;
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.remove_suffix(1);
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.front()))) line.remove_prefix(1);
        if (line.empty()) continue;
        if (!out.empty()) out += "; ";
        for (std::size_t i = 0; i < line.size();) {
            if (line.compare(i, 5, "data:") == 0) {  // elide the base64 payload
                out += "data:...";
                while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])) && line[i] != '"') ++i;
            } else {
                out += line[i++];
            }
        }
    }
    constexpr std::size_t max_len = 300;
    if (out.size() > max_len) out = out.substr(0, max_len - 3) + "...";
    return out;
}

// ---- the file, before tinygltf sees it ----------------------------------------------------------

std::vector<unsigned char> read_file(const std::string& path, const MemoryBudget& budget) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw SceneError(printable(path + ": is a directory, not a glTF file"));
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) {
        const int err = errno;
        throw SceneError(printable(path + ": cannot open glTF file (" + std::strerror(err) + ")"));
    }
    const std::streamoff size = in.tellg();
    if (size < 0 || std::uint64_t(size) > std::numeric_limits<std::uint32_t>::max())
        throw SceneError(printable(path + ": cannot read glTF file (unknown size, or larger than the 4 GiB glTF allows)"));
    if (size == 0) throw SceneError(printable(path + ": is empty, not a glTF file"));
    if (std::uint64_t(size) > budget.bytes)
        throw SceneError(printable(path + ": is " + format_bytes(std::uint64_t(size)) + ", more than " + describe(budget)));
    std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size)) {
        const int err = errno;
        throw SceneError(printable(path + ": cannot read glTF file (" + std::strerror(err) + ")"));
    }
    return bytes;
}

struct GlbChunks {
    std::string_view json;
    std::optional<std::size_t> bin_size;  // none: no BIN chunk
};

// The GLB container: header and chunk lengths must fit the file (tinygltf trusts the BIN length).
GlbChunks check_glb(const std::string& path, const std::vector<unsigned char>& bytes) {
    const std::size_t size = bytes.size();
    auto u32 = [&](std::size_t at) {
        std::uint32_t v;
        std::memcpy(&v, bytes.data() + at, 4);
        return v;
    };
    if (size < 20)
        fail(path, "GLB", "truncated: " + std::to_string(size) + " bytes, the GLB and JSON chunk headers need 20");
    if (u32(4) != 2) fail(path, "GLB", "container version " + std::to_string(u32(4)) + "; only version 2 is supported");
    const std::uint64_t length = u32(8);
    if (length > size)
        fail(path, "GLB",
             "truncated: the header says " + std::to_string(length) + " bytes, the file has " + std::to_string(size));
    if (u32(16) != 0x4E4F534Au) fail(path, "GLB", "the first chunk is not JSON");
    const std::uint64_t json_end = 20 + std::uint64_t(u32(12));
    if (json_end > length)
        fail(path, "GLB",
             "truncated: the JSON chunk needs " + std::to_string(json_end) + " bytes, the file has " + std::to_string(length));

    GlbChunks chunks;
    chunks.json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, u32(12));
    if (json_end == length) return chunks;
    if (json_end + 8 > length) fail(path, "GLB", "truncated: a partial chunk header follows the JSON chunk");
    const std::uint64_t bin_end = json_end + 8 + u32(json_end);
    if (u32(json_end + 4) == 0x004E4942u) {  // "BIN\0"
        if (bin_end > length)
            fail(path, "GLB",
                 "truncated: the BIN chunk needs " + std::to_string(bin_end) + " bytes, the file has " + std::to_string(length));
        chunks.bin_size = u32(json_end);
    }
    return chunks;
}

std::optional<std::uint64_t> unsigned_field(const Json& object, const char* key) {
    const auto it = object.find(key);
    if (it == object.end() || !it->is_number_unsigned()) return std::nullopt;
    return it->get<std::uint64_t>();
}

std::string url_decode(std::string_view s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out += static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

// Bytes a base64 data URI decodes to (tinygltf stops at the first character outside the alphabet).
std::uint64_t data_uri_size(std::string_view uri) {
    const std::size_t comma = uri.find(',');
    if (comma == std::string_view::npos) return 0;
    std::uint64_t chars = 0;
    for (std::size_t i = comma + 1; i < uri.size(); ++i) {
        const char c = uri[i];
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/')) break;
        ++chars;
    }
    return chars * 3 / 4;
}

// What tinygltf reports without naming the element (missing or short buffer files, JSON syntax) or
// does not check at all (an image's bufferView outside its buffer, which it would read past).
void preflight(const std::string& path, std::string_view text, const fs::path& base_dir, bool glb,
               std::optional<std::size_t> bin_size, const MemoryBudget& budget) {
    Json doc;
    try {
        doc = Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {
        const auto* parse = dynamic_cast<const Json::parse_error*>(&e);
        const std::size_t pos = std::min<std::size_t>(parse && parse->byte > 0 ? parse->byte - 1 : 0, text.size());
        const std::string_view before = text.substr(0, pos);
        const std::size_t line = 1 + std::count(before.begin(), before.end(), '\n');
        const std::size_t nl = before.rfind('\n');
        const std::size_t column = nl == std::string_view::npos ? pos + 1 : pos - nl;
        std::string reason = e.what();
        if (const std::size_t c = reason.find("column "); c != std::string::npos)
            if (const std::size_t colon = reason.find(": ", c); colon != std::string::npos) reason = reason.substr(colon + 2);
        if (pos >= text.size()) reason += " (truncated file?)";
        fail(path, "line " + std::to_string(line) + ", column " + std::to_string(column), "invalid JSON: " + reason);
    }
    if (!doc.is_object()) fail(path, "JSON", "the top level is not an object, so this is not a glTF file");

    const Json empty = Json::array();
    const auto array = [&](const char* key) -> const Json& {
        const auto it = doc.find(key);
        return it != doc.end() && it->is_array() ? *it : empty;
    };
    const Json& buffers = array("buffers");
    const Json& views = array("bufferViews");
    const Json& images = array("images");

    std::uint64_t buffer_bytes = 0;  // tinygltf loads them all
    for (std::size_t i = 0; i < buffers.size(); ++i) {
        const Json& b = buffers[i];
        const auto length = b.is_object() ? unsigned_field(b, "byteLength") : std::nullopt;
        if (!length) continue;  // tinygltf reports the malformed entry
        const std::string element = indexed("buffers", std::int64_t(i));
        // glTF requires >= 1, and tinygltf copies a GLB buffer with data.at(0), which throws on 0.
        if (*length == 0) fail(path, element, "byteLength must be >= 1");
        buffer_bytes = add_sat(buffer_bytes, *length);
        if (buffer_bytes > budget.bytes)
            fail(path, element, "brings the buffers to " + format_bytes(buffer_bytes) + ", more than " + describe(budget));
        const auto uri = b.find("uri");
        if (uri != b.end() && uri->is_string() && !uri->get<std::string>().empty()) {
            const std::string u = uri->get<std::string>();
            if (u.rfind("data:", 0) == 0) {
                if (const auto n = data_uri_size(u); n != *length)
                    fail(path, element,
                         "data URI holds " + std::to_string(n) + " bytes, byteLength says " + std::to_string(*length));
                continue;
            }
            const fs::path file = base_dir / url_decode(u);
            std::error_code ec;
            const auto size = fs::file_size(file, ec);
            if (ec) fail(path, element, "cannot open '" + u + "' (" + ec.message() + ")");
            if (size != *length)
                fail(path, element, "'" + u + "' has " + std::to_string(size) + " bytes, byteLength says " +
                                        std::to_string(*length) + (size < *length ? " (truncated?)" : ""));
        } else if (glb && i == 0) {
            if (!bin_size) fail(path, element, "has no uri and the GLB has no BIN chunk");
            if (*length > *bin_size)
                fail(path, element,
                     "byteLength " + std::to_string(*length) + " exceeds the GLB BIN chunk (" + std::to_string(*bin_size) +
                         " bytes)");
        } else {
            fail(path, element, glb ? "has no uri (only buffers[0] may be the GLB BIN chunk)" : "has no uri");
        }
    }

    for (std::size_t i = 0; i < images.size(); ++i) {
        const auto view_index = images[i].is_object() ? unsigned_field(images[i], "bufferView") : std::nullopt;
        if (!view_index || *view_index >= views.size() || !views[*view_index].is_object()) continue;  // tinygltf reports these
        const Json& view = views[*view_index];
        const auto buffer = unsigned_field(view, "buffer");
        const auto length = unsigned_field(view, "byteLength");
        if (!buffer || !length || *buffer >= buffers.size() || !buffers[*buffer].is_object()) continue;
        const auto buffer_length = unsigned_field(buffers[*buffer], "byteLength");
        const std::uint64_t needs = add_sat(unsigned_field(view, "byteOffset").value_or(0), *length);
        if (buffer_length && needs > *buffer_length)
            fail(path, indexed("images", std::int64_t(i)),
                 indexed("bufferViews", std::int64_t(*view_index)) + " overruns " + indexed("buffers", std::int64_t(*buffer)) +
                     " (needs " + std::to_string(needs) + " bytes, has " + std::to_string(*buffer_length) + ")");
    }
}

// ---- accessors ----------------------------------------------------------------------------------

enum class Semantic { position, normal, texcoord, indices };

const char* semantic_name(Semantic s) {
    switch (s) {
        case Semantic::position: return "POSITION";
        case Semantic::normal: return "NORMAL";
        case Semantic::texcoord: return "TEXCOORD_0";
        case Semantic::indices: return "indices";
    }
    return "?";
}

std::size_t component_bytes(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;  // not a glTF 2.0 component type
    }
}

std::string component_name(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "componentType " + std::to_string(component_type);
    }
}

std::string type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "type " + std::to_string(type);
    }
}

// The formats glTF 2.0 allows for the attributes read here (core spec 3.7.2.1).
bool format_allowed(Semantic s, const tinygltf::Accessor& a) {
    const int c = a.componentType;
    switch (s) {
        case Semantic::position:
        case Semantic::normal: return a.type == TINYGLTF_TYPE_VEC3 && c == TINYGLTF_COMPONENT_TYPE_FLOAT;
        case Semantic::texcoord:
            return a.type == TINYGLTF_TYPE_VEC2 &&
                   (c == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                    (a.normalized &&
                     (c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)));
        case Semantic::indices:
            return a.type == TINYGLTF_TYPE_SCALAR && !a.normalized &&
                   (c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE || c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
                    c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    }
    return false;
}

const char* format_rule(Semantic s) {
    switch (s) {
        case Semantic::position:
        case Semantic::normal: return "VEC3 of FLOAT";
        case Semantic::texcoord: return "VEC2 of FLOAT or of normalized UNSIGNED_BYTE / UNSIGNED_SHORT";
        case Semantic::indices: return "SCALAR of UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT";
    }
    return "?";
}

int component_count(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;  // matrices: never read here
    }
}

// One component, with glTF's normalisation (spec 3.11): unsigned c / max, signed max(c / max, -1).
double read_component(const unsigned char* p, int component_type, bool normalized) {
    auto load = [p]<typename T>(T) {
        T v;
        std::memcpy(&v, p, sizeof v);
        return v;
    };
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const double v = load(std::int8_t{});
            return normalized ? std::max(v / 127.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
            const double v = load(std::uint8_t{});
            return normalized ? v / 255.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            const double v = load(std::int16_t{});
            return normalized ? std::max(v / 32767.0, -1.0) : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            const double v = load(std::uint16_t{});
            return normalized ? v / 65535.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
            const double v = load(std::uint32_t{});
            return normalized ? v / 4294967295.0 : v;
        }
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return load(float{});
    }
    return 0.0;  // unreachable: component types are checked before reading
}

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

// ---- helpers on numbers -------------------------------------------------------------------------

bool all_finite(const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

bool all_finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// The exact sRGB EOTF (IEC 61966-2-1), not a 2.2 gamma, so texels match what an sRGB sampler decodes.
double srgb_to_linear(double c) {
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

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

// ---- the importer -------------------------------------------------------------------------------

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

    GltfImport run() {
        for (const std::string& ext : model_.extensionsRequired)
            if (ext != "KHR_lights_punctual") fail("extensionsRequired", ext + " is not supported");
        for (const std::string& ext : model_.extensionsUsed)  // optional, but it moves textures: say so
            if (ext == "KHR_texture_transform") warn("extensionsUsed", ext + " ignored (textures are mapped untransformed)");
        const Roots roots = root_nodes();
        const std::vector<bool> reached = traverse(roots.nodes, roots.element);
        if (model_.scenes.empty()) {
            warn("scenes", "the file has no scene; imported every node without a parent");
            // Every node then hangs below a root or in a loop of children that no root reaches.
            if (const auto it = std::find(reached.begin(), reached.end(), false); it != reached.end())
                warn(indexed("nodes", it - reached.begin()),
                     "not imported, nor any node of its cycle: the nodes are each other's children, so none is a root");
        }
        if (have_bounds_) {
            out_.bounds_min = bounds_min_;
            out_.bounds_max = bounds_max_;
        }
        return std::move(out_);
    }

private:
    [[noreturn]] void fail(const std::string& element, const std::string& problem) const { scene::fail(path_, element, problem); }
    void warn(const std::string& element, const std::string& what) {
        out_.warnings.push_back(printable(path_ + ": " + element + ": " + what));
    }

    // ---- byte ranges ----

    // A bufferView, checked to lie inside its buffer.
    const tinygltf::BufferView& checked_view(int view_index, const std::string& user) const {
        if (view_index < 0 || std::size_t(view_index) >= model_.bufferViews.size())
            fail(user, indexed("bufferViews", view_index) + " does not exist");
        const tinygltf::BufferView& view = model_.bufferViews[std::size_t(view_index)];
        const std::string element = indexed("bufferViews", view_index);
        if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
            fail(element, indexed("buffers", view.buffer) + " does not exist");
        const std::size_t size = model_.buffers[std::size_t(view.buffer)].data.size();
        const std::uint64_t needs = add_sat(view.byteOffset, view.byteLength);
        if (needs > size)
            fail(element, "overruns " + indexed("buffers", view.buffer) + " (needs " + std::to_string(needs) + " bytes, has " +
                              std::to_string(size) + ")");
        return view;
    }

    // The first byte of `count` elements `stride` apart at `offset` in a bufferView, once the whole
    // range is known to lie inside the view (and the view inside its buffer).
    const unsigned char* view_bytes(int view_index, std::uint64_t offset, std::uint64_t stride, std::uint64_t count,
                                    std::uint64_t element_size, const std::string& user) const {
        const tinygltf::BufferView& view = checked_view(view_index, user);
        const std::uint64_t needs = span_end(offset, stride, count, element_size);
        if (needs > view.byteLength)
            fail(user, "overruns " + indexed("bufferViews", view_index) + " (needs " + std::to_string(needs) + " bytes, has " +
                           std::to_string(view.byteLength) + ")");
        return model_.buffers[std::size_t(view.buffer)].data.data() + view.byteOffset + offset;
    }

    // Reads an accessor used as `semantic` by `user` (e.g. "meshes[0].primitives[1]").
    AccessorValues read_accessor(int index, Semantic semantic, const std::string& user) const {
        if (index < 0 || std::size_t(index) >= model_.accessors.size())
            fail(user, std::string(semantic_name(semantic)) + " refers to " + indexed("accessors", index) +
                           ", which does not exist");
        const tinygltf::Accessor& a = model_.accessors[std::size_t(index)];
        const std::string name = indexed("accessors", index);
        if (!format_allowed(semantic, a))
            fail(name, std::string(semantic_name(semantic)) + " must be " + format_rule(semantic) + ", not " + type_name(a.type) +
                           " of " + (a.normalized ? "normalized " : "") + component_name(a.componentType));

        // Decoded to doubles, then copied into the mesh: a count the file need not back with bytes
        // (no bufferView) or a large buffer of floats grows several times over.
        const std::uint64_t decoded = mul_sat(mul_sat(a.count, std::uint64_t(component_count(a.type))), 2 * sizeof(double));
        if (decoded > budget_.bytes)
            fail(name, "count " + std::to_string(a.count) + " would take about " + format_bytes(decoded) + " decoded, more than " +
                           describe(budget_));

        AccessorValues out;
        out.count = a.count;
        out.components = component_count(a.type);
        const std::size_t component_size = component_bytes(a.componentType);
        const std::size_t element_size = component_size * std::size_t(out.components);

        if (a.bufferView >= 0) {
            const tinygltf::BufferView& view = checked_view(a.bufferView, name);
            if (view.byteStride != 0 && (view.byteStride < element_size || view.byteStride > 252))
                fail(indexed("bufferViews", a.bufferView),
                     "byteStride " + std::to_string(view.byteStride) + " does not fit " + name + " (elements of " +
                         std::to_string(element_size) + " bytes; at most 252)");
            const std::size_t stride = view.byteStride != 0 ? view.byteStride : element_size;
            const unsigned char* base = view_bytes(a.bufferView, a.byteOffset, stride, a.count, element_size, name);
            out.values.resize(a.count * std::size_t(out.components));
            for (std::size_t e = 0; e < a.count; ++e)
                for (int c = 0; c < out.components; ++c)
                    out.values[e * std::size_t(out.components) + std::size_t(c)] =
                        read_component(base + e * stride + std::size_t(c) * component_size, a.componentType, a.normalized);
        } else {
            // No bufferView: zeros (spec 3.6.2.3), normally with a sparse substitution on top.
            if (a.count > max_unbacked_elements)
                fail(name, "count " + std::to_string(a.count) + " is too large for an accessor without a bufferView");
            out.values.assign(a.count * std::size_t(out.components), 0.0);
        }
        if (a.sparse.isSparse) apply_sparse(a, name, component_size, element_size, out);
        return out;
    }

    void apply_sparse(const tinygltf::Accessor& a, const std::string& name, std::size_t component_size, std::size_t element_size,
                      AccessorValues& out) const {
        const auto& sparse = a.sparse;
        if (sparse.count < 1 || std::size_t(sparse.count) > a.count)
            fail(name,
                 "sparse.count " + std::to_string(sparse.count) + " is not in [1, count = " + std::to_string(a.count) + "]");
        const int index_type = sparse.indices.componentType;
        if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail(name, "sparse.indices.componentType must be UNSIGNED_BYTE / UNSIGNED_SHORT / UNSIGNED_INT, not " +
                           component_name(index_type));
        if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) fail(name, "a sparse byteOffset is negative");
        const std::size_t n = std::size_t(sparse.count);
        const std::size_t index_size = component_bytes(index_type);
        const unsigned char* indices = view_bytes(sparse.indices.bufferView, std::uint64_t(sparse.indices.byteOffset), index_size,
                                                  n, index_size, name + ".sparse.indices");
        const unsigned char* values = view_bytes(sparse.values.bufferView, std::uint64_t(sparse.values.byteOffset), element_size,
                                                 n, element_size, name + ".sparse.values");
        for (std::size_t k = 0; k < n; ++k) {
            const auto target = static_cast<std::uint64_t>(read_component(indices + k * index_size, index_type, false));
            if (target >= a.count)
                fail(name, "sparse.indices[" + std::to_string(k) + "] is " + std::to_string(target) + ", beyond count " +
                               std::to_string(a.count));
            for (int c = 0; c < out.components; ++c)
                out.values[target * std::size_t(out.components) + std::size_t(c)] =
                    read_component(values + k * element_size + std::size_t(c) * component_size, a.componentType, a.normalized);
        }
    }

    // ---- meshes ----

    const PrimitiveImport& primitive(int mesh_index, int primitive_index) {
        const auto key = std::make_pair(mesh_index, primitive_index);
        if (auto it = primitives_.find(key); it != primitives_.end()) return it->second;
        return primitives_[key] = build_primitive(mesh_index, primitive_index);
    }

    PrimitiveImport build_primitive(int mesh_index, int primitive_index) {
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

    void check_count(const AccessorValues& values, std::size_t vertex_count, const char* name, int accessor,
                     const std::string& where) const {
        if (values.count != vertex_count)
            fail(where, std::string(name) + " (" + indexed("accessors", accessor) + ") has " + std::to_string(values.count) +
                            " elements, POSITION has " + std::to_string(vertex_count));
    }

    // Normals: given ones normalised, bad or missing ones computed from the faces.
    void fill_normals(TriangleMesh& mesh, int normal_accessor, const std::string& where) {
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
    static std::size_t compute_normals(TriangleMesh& mesh, const std::vector<bool>& needs) {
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

    // ---- materials and textures ----

    const MaterialImport& material_import(int index, const std::string& user) {
        if (auto it = materials_.find(index); it != materials_.end()) return it->second;
        MaterialImport m;
        if (index < 0) {  // glTF's default material: white, metallic 1, roughness 1 (a rough metal)
            m.material = phong_material(glm::dvec3(1.0), 1.0, 1.0);
            return materials_[index] = m;
        }
        if (std::size_t(index) >= model_.materials.size()) fail(user, indexed("materials", index) + " does not exist");
        const tinygltf::Material& mat = model_.materials[std::size_t(index)];
        const std::string element = indexed("materials", index);
        const tinygltf::PbrMetallicRoughness& pbr = mat.pbrMetallicRoughness;

        if (pbr.baseColorFactor.size() != 4 || !all_finite(pbr.baseColorFactor))
            fail(element, "pbrMetallicRoughness.baseColorFactor must be 4 finite numbers");
        const auto& base = pbr.baseColorFactor;
        if (!std::isfinite(pbr.roughnessFactor)) fail(element, "pbrMetallicRoughness.roughnessFactor is not finite");
        if (pbr.roughnessFactor < 0.0 || pbr.roughnessFactor > 1.0)
            warn(element, "roughnessFactor " + format_number(pbr.roughnessFactor) + " clamped to [0, 1]");
        if (!std::isfinite(pbr.metallicFactor)) fail(element, "pbrMetallicRoughness.metallicFactor is not finite");
        m.material = phong_material(glm::clamp(glm::dvec3(base[0], base[1], base[2]), 0.0, 1.0),
                                    std::clamp(pbr.metallicFactor, 0.0, 1.0), pbr.roughnessFactor);

        // Extras carry Phong parameters that the PBR model cannot express; they win.
        if (mat.extras.IsObject()) {
            if (mat.extras.Has("shininess")) {
                const tinygltf::Value& s = mat.extras.Get("shininess");
                // The same limit as scene files: s^m stays finite in float.
                if (!s.IsNumber() || !(s.GetNumberAsDouble() >= 0.0 && s.GetNumberAsDouble() <= 1e4))
                    fail(element, "extras.shininess must be a number in [0, 10000]");
                m.material.shininess = s.GetNumberAsDouble();
            }
            if (mat.extras.Has("specular")) {
                const tinygltf::Value& s = mat.extras.Get("specular");
                bool ok = s.IsArray() && s.ArrayLen() == 3;
                for (int c = 0; ok && c < 3; ++c) {
                    const tinygltf::Value& x = s.Get(c);
                    ok = x.IsNumber() && x.GetNumberAsDouble() >= 0.0 && x.GetNumberAsDouble() <= 1.0;
                    if (ok) m.material.specular[c] = x.GetNumberAsDouble();
                }
                if (!ok) fail(element, "extras.specular must be 3 numbers in [0, 1]");
            }
        }

        if (const int t = pbr.baseColorTexture.index; t >= 0) {
            if (std::size_t(t) >= model_.textures.size())
                fail(element, "baseColorTexture refers to " + indexed("textures", t) + ", which does not exist");
            const int source = model_.textures[std::size_t(t)].source;
            if (pbr.baseColorTexture.texCoord != 0) {
                warn(element, "baseColorTexture uses TEXCOORD_" + std::to_string(pbr.baseColorTexture.texCoord) +
                                  "; only TEXCOORD_0 is imported, texture ignored");
            } else if (source < 0) {
                warn(indexed("textures", t), "has no source image (an extension format?); texture ignored");
            } else if (std::size_t(source) >= model_.images.size()) {
                fail(indexed("textures", t), "source refers to " + indexed("images", source) + ", which does not exist");
            } else {
                m.image = source;
            }
        }
        return materials_[index] = m;
    }

    int texture_for_image(int image_index) {
        if (auto it = textures_.find(image_index); it != textures_.end()) return it->second;
        const tinygltf::Image& image = model_.images[std::size_t(image_index)];
        const std::string element = indexed("images", image_index);
        if (image.image.empty()) fail(element, "has no pixels (a missing file, or data stb_image cannot decode)");
        const int comps = image.component;
        if (image.width < 1 || image.height < 1 || comps < 1 || comps > 4 || (image.bits != 8 && image.bits != 16))
            fail(element,
                 "unsupported pixel layout (" + std::to_string(comps) + " channels of " + std::to_string(image.bits) + " bits)");
        const std::size_t texels = std::size_t(image.width) * std::size_t(image.height);
        const std::size_t bytes = std::size_t(image.bits / 8);
        if (image.image.size() < texels * std::size_t(comps) * bytes)
            fail(element, "decoded pixel data is shorter than its size says");

        // 8-bit channels go through a table: 256 pow() calls instead of three per texel.
        static const std::array<float, 256> srgb8 = [] {
            std::array<float, 256> table{};
            for (int i = 0; i < 256; ++i) table[std::size_t(i)] = float(srgb_to_linear(i / 255.0));
            return table;
        }();
        const auto channel = [&](std::size_t texel, int c, bool srgb) -> float {
            const unsigned char* p = image.image.data() + (texel * std::size_t(comps) + std::size_t(c)) * bytes;
            if (bytes == 1) return srgb ? srgb8[*p] : float(*p / 255.0);
            std::uint16_t v;
            std::memcpy(&v, p, 2);
            return float(srgb ? srgb_to_linear(v / 65535.0) : v / 65535.0);
        };

        Texture tex;
        const bool file_uri = !image.uri.empty() && image.uri.rfind("data:", 0) != 0;
        tex.name = !image.name.empty() ? image.name : file_uri ? image.uri : element;
        tex.width = image.width;
        tex.height = image.height;
        tex.rgba.resize(texels * 4);
        const bool has_alpha = comps == 2 || comps == 4;
        const int colour_channels = has_alpha ? comps - 1 : comps;  // 1 (grey) or 3
        for (std::size_t t = 0; t < texels; ++t) {
            for (int c = 0; c < 3; ++c) tex.rgba[t * 4 + std::size_t(c)] = channel(t, colour_channels == 1 ? 0 : c, true);
            tex.rgba[t * 4 + 3] = has_alpha ? channel(t, comps - 1, false) : 1.0f;  // alpha is linear already
        }
        out_.textures.push_back(std::move(tex));
        return textures_[image_index] = int(out_.textures.size()) - 1;
    }

    // ---- nodes ----

    struct Roots {
        std::vector<int> nodes;
        std::string element;  // who lists them, for messages
    };

    // The scene's root nodes: the default scene, else the first, else every node without a parent.
    Roots root_nodes() const {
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

    glm::dmat4 local_matrix(int index) const {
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
    std::vector<bool> traverse(const std::vector<int>& roots, const std::string& from) {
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

    void import_node(int index, const glm::dmat4& world) {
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
    void check_coordinates(const glm::dvec3& p, const std::string& element, const std::string& what) const {
        for (int i = 0; i < 3; ++i)
            if (!(std::abs(p[i]) <= max_coordinate))
                fail(element, what + " " + format_number(p[i]) + " (world " + "xyz"[i] +
                                  ") is outside [-1e+09, 1e+09], the limit of scene coordinates");
    }

    void grow_bounds(const TriangleMesh& mesh, const glm::dmat4& world, const std::string& element) {
        for (std::uint32_t v : mesh.indices) {
            const glm::dvec3 p = glm::dvec3(world * glm::dvec4(mesh.positions[v], 1.0));
            check_coordinates(p, element, "vertex " + std::to_string(v));
            bounds_min_ = have_bounds_ ? glm::min(bounds_min_, p) : p;
            bounds_max_ = have_bounds_ ? glm::max(bounds_max_, p) : p;
            have_bounds_ = true;
        }
    }

    // A node's -Z (or +Y) in world space, unit length; fails on a singular transform.
    glm::dvec3 world_axis(const glm::dmat4& world, const glm::dvec3& axis, const std::string& element, const char* what) const {
        const glm::dvec3 d = glm::dmat3(world) * axis;
        const double len = glm::length(d);
        if (!(len > 1e-12) || !std::isfinite(len)) fail(element, std::string(what) + " is degenerate (singular transform)");
        return d / len;
    }

    void import_camera(int index, const std::string& node_element, const glm::dmat4& world) {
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
            warn(node_element, std::string("the camera's up (the node's +Y) is parallel to its view direction (-Z); used world ") +
                                   (vertical ? "-Z" : "+Y") + " as up");
        }
        c.fov_y_deg = glm::degrees(p.yfov);
        c.near_plane = p.znear;
        c.far_plane = far_plane;
        if (const std::string w = depth_range_warning(c); !w.empty()) warn(element, "perspective.znear: " + w);
        out_.camera = c;
    }

    void import_light(int index, const std::string& node_element, const glm::dmat4& world) {
        if (index < 0 || std::size_t(index) >= model_.lights.size())
            fail(node_element, "KHR_lights_punctual.lights[" + std::to_string(index) + "] does not exist");
        const tinygltf::Light& light = model_.lights[std::size_t(index)];
        const std::string element = "KHR_lights_punctual.lights[" + std::to_string(index) + "]";
        glm::dvec3 color(1.0);
        if (!light.color.empty()) {
            const auto& c = light.color;
            if (c.size() != 3 || !all_finite(c) || *std::min_element(c.begin(), c.end()) < 0.0)
                fail(element, "color must be 3 finite numbers >= 0");
            color = glm::dvec3(light.color[0], light.color[1], light.color[2]);
        }
        if (!std::isfinite(light.intensity) || light.intensity < 0.0) fail(element, "intensity must be a finite number >= 0");
        if (!std::isfinite(light.range) || light.range < 0.0) fail(element, "range must be a finite number > 0");
        const double peak = std::max({color.r, color.g, color.b}) * light.intensity;
        if (peak > max_radiance)
            fail(element, "color * intensity must be <= 1e+12, as in scene files (got " + format_number(peak) + ")");

        if (light.type == "directional") {
            out_.directional_lights.push_back(
                {world_axis(world, glm::dvec3(0.0, 0.0, -1.0), node_element, "light direction"), color * light.intensity});
            return;
        }
        if (light.type != "point" && light.type != "spot") {
            warn(element, "skipped: unknown light type \"" + light.type + "\"");
            return;
        }
        if (light.type == "spot") warn(element, "spot light imported as a point light (cone ignored)");
        PointLight point;
        point.position = glm::dvec3(world * glm::dvec4(0.0, 0.0, 0.0, 1.0));
        check_coordinates(point.position, node_element, "light position");
        point.color = color * light.intensity;
        if (light.range > 0.0) point.range = light.range;  // tinygltf: 0 = absent = infinite
        out_.point_lights.push_back(point);
    }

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

}  // namespace

GltfImport import_gltf(const std::string& path, const MemoryBudget& budget) {
    const std::vector<unsigned char> bytes = read_file(path, budget);
    const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;  // by content, not extension
    std::string_view json_text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    std::optional<std::size_t> bin_size;
    if (glb) {
        const GlbChunks chunks = check_glb(path, bytes);
        json_text = chunks.json;
        bin_size = chunks.bin_size;
    }
    check_json_nesting(json_text, path, glb ? "GLB JSON chunk, " : "");  // before tinygltf recurses into it
    const fs::path base_dir = fs::path(path).parent_path();
    preflight(path, json_text, base_dir, glb, bin_size, budget);

    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const unsigned size = static_cast<unsigned>(bytes.size());  // read_file caps it at 4 GiB
    const bool ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir.string())
                        : loader.LoadASCIIFromString(&model, &err, &warn, json_text.data(), size, base_dir.string());
    if (!ok) fail(path, "tinygltf", err.empty() ? "could not load the file" : one_line(err));

    std::vector<std::string> warnings;
    if (!err.empty()) warnings.push_back(printable(path + ": tinygltf: " + one_line(err)));  // loaded, but it complained
    if (!warn.empty()) warnings.push_back(printable(path + ": tinygltf: " + one_line(warn)));
    return Importer(path, std::move(model), std::move(warnings), budget).run();
}

}  // namespace scene
