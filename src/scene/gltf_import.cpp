// glTF import: the file, checked before tinygltf parses it (size, GLB container, JSON nesting,
// buffers and data URIs), tinygltf's load, and the Importer's run over what it loaded. What is read
// from the model is validated by the Importer's parts (gltf_importer.h), because tinygltf checks
// little and a bad file must end in a one-line SceneError, never a crash or a silently wrong mesh.
#include "scene/gltf_import.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "scene/gltf_importer.h"
#include "scene/json_nesting.h"
#include "scene/saturating.h"

namespace scene::gltf {

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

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
             "truncated: the JSON chunk needs " + std::to_string(json_end) + " bytes, the file has " +
                 std::to_string(length));

    GlbChunks chunks;
    chunks.json = std::string_view(reinterpret_cast<const char*>(bytes.data()) + 20, u32(12));
    if (json_end == length) return chunks;
    if (json_end + 8 > length) fail(path, "GLB", "truncated: a partial chunk header follows the JSON chunk");
    const std::uint64_t bin_end = json_end + 8 + u32(json_end);
    if (u32(json_end + 4) == 0x004E4942u) {  // "BIN\0"
        if (bin_end > length)
            fail(path, "GLB",
                 "truncated: the BIN chunk needs " + std::to_string(bin_end) + " bytes, the file has " +
                     std::to_string(length));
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
            if (const std::size_t colon = reason.find(": ", c); colon != std::string::npos)
                reason = reason.substr(colon + 2);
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
                fail(path, element,
                     "'" + u + "' has " + std::to_string(size) + " bytes, byteLength says " + std::to_string(*length) +
                         (size < *length ? " (truncated?)" : ""));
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
        if (!view_index || *view_index >= views.size() || !views[*view_index].is_object())
            continue;  // tinygltf reports these
        const Json& view = views[*view_index];
        const auto buffer = unsigned_field(view, "buffer");
        const auto length = unsigned_field(view, "byteLength");
        if (!buffer || !length || *buffer >= buffers.size() || !buffers[*buffer].is_object()) continue;
        const auto buffer_length = unsigned_field(buffers[*buffer], "byteLength");
        const std::uint64_t needs = add_sat(unsigned_field(view, "byteOffset").value_or(0), *length);
        if (buffer_length && needs > *buffer_length)
            fail(path, indexed("images", std::int64_t(i)),
                 indexed("bufferViews", std::int64_t(*view_index)) + " overruns " +
                     indexed("buffers", std::int64_t(*buffer)) + " (needs " + std::to_string(needs) + " bytes, has " +
                     std::to_string(*buffer_length) + ")");
    }
}

}  // namespace

GltfImport Importer::run() {
    for (const std::string& ext : model_.extensionsRequired)
        if (ext != "KHR_lights_punctual" && ext != "KHR_materials_emissive_strength")
            fail("extensionsRequired", ext + " is not supported");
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

[[noreturn]] void Importer::fail(const std::string& element, const std::string& problem) const {
    gltf::fail(path_, element, problem);
}

void Importer::warn(const std::string& element, const std::string& what) {
    out_.warnings.push_back(printable(path_ + ": " + element + ": " + what));
}

}  // namespace scene::gltf

namespace scene {

GltfImport import_gltf(const std::string& path, const MemoryBudget& budget) {
    using namespace gltf;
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
    std::vector<std::string> files = {path};
    const auto external = [&](const std::string& uri) {
        if (!uri.empty() && uri.rfind("data:", 0) != 0) files.push_back((base_dir / url_decode(uri)).string());
    };
    for (const tinygltf::Buffer& b : model.buffers) external(b.uri);
    for (const tinygltf::Image& i : model.images) external(i.uri);
    GltfImport imported = Importer(path, std::move(model), std::move(warnings), budget).run();
    imported.files = std::move(files);
    return imported;
}

}  // namespace scene
