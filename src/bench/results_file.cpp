#include "bench/results_file.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "bench/result_columns.h"
#include "scene/bounded_read.h"
#include "scene/json_nesting.h"

namespace bench {
namespace fs = std::filesystem;
namespace {

using Json = nlohmann::json;

struct Fail {
    const std::string& path;
    [[noreturn]] void operator()(const std::string& where, const std::string& problem) const {
        throw std::runtime_error(path + ": " + where + ": " + problem);
    }
};

// JSON's own text for a value, shortened: what an error shows of a wrong value.
std::string shown(const Json& v) {
    std::string text = v.dump();
    return text.size() > 40 ? text.substr(0, 37) + "..." : text;
}

bool is_whole(const Json& v) { return v.is_number_unsigned() || (v.is_number_integer() && v.get<std::int64_t>() >= 0); }

std::uint64_t whole_in(const Json& v, std::uint64_t lo, std::uint64_t hi, const Fail& fail, const std::string& where) {
    if (!is_whole(v) || v.get<std::uint64_t>() < lo || v.get<std::uint64_t>() > hi)
        fail(where, "is " + shown(v) + ", not a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v.get<std::uint64_t>();
}

std::string text_of(const Json& object, const char* key, const Fail& fail, const std::string& where) {
    const auto it = object.find(key);
    if (it == object.end()) fail(where, "lacks \"" + std::string(key) + "\"");
    if (!it->is_string()) fail(where + "." + key, "is " + shown(*it) + ", not a string");
    return it->get<std::string>();
}

bool finite_or_null(const Json& v) { return v.is_null() || (v.is_number() && std::isfinite(v.get<double>())); }

// "images/NAME" with NAME one plain component: nothing above the folder, nothing absolute.
bool is_image_path(const std::string& rel) {
    if (!rel.starts_with("images/")) return false;
    const std::string name = rel.substr(7);
    return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
           name.find('\0') == std::string::npos;
}

void check_field(const Json& v, Kind kind, const Fail& fail, const std::string& where) {
    switch (kind) {
        case Kind::text:
            if (!v.is_string() || v.get<std::string>().empty()) fail(where, "is " + shown(v) + ", not a non-empty string");
            return;
        case Kind::optional_text:
            if (!v.is_string() && !v.is_null()) fail(where, "is " + shown(v) + ", not a string or null");
            return;
        case Kind::whole:
            if (!is_whole(v)) fail(where, "is " + shown(v) + ", not a whole number >= 0");
            return;
        case Kind::count:
            if (!is_whole(v) && !v.is_null()) fail(where, "is " + shown(v) + ", not a whole number >= 0 or null");
            return;
        case Kind::number:
            if (!finite_or_null(v)) fail(where, "is " + shown(v) + ", not a finite number or null");
            return;
        case Kind::pass_times:
            if (v.is_null()) return;
            if (!v.is_object() || v.size() != 3) fail(where, "is " + shown(v) + ", not {\"median\", \"min\", \"max\"}");
            for (const char* stat : {"median", "min", "max"}) {
                const auto it = v.find(stat);
                if (it == v.end()) fail(where, "lacks \"" + std::string(stat) + "\"");
                if (!finite_or_null(*it)) fail(where + "." + stat, "is " + shown(*it) + ", not a finite number or null");
            }
            return;
        case Kind::image:
            if (!v.is_string() || !is_image_path(v.get<std::string>()))
                fail(where, "is " + shown(v) + ", not a file name inside images/ (\"images/NAME\")");
            return;
    }
}

void check_machine(const Json& j, const Fail& fail) {
    const auto it = j.find("machine");
    if (it == j.end() || !it->is_object()) fail("machine", "missing, or not an object");
    for (const char* key : {"device", "driver", "cpu", "commit", "date"}) text_of(*it, key, fail, "machine");
}

std::uint64_t check_parameters(const Json& j, const Fail& fail) {
    const auto it = j.find("parameters");
    if (it == j.end() || !it->is_object()) fail("parameters", "missing, or not an object");
    const auto size = it->find("sweep_size");
    if (size == it->end()) fail("parameters", "lacks \"sweep_size\"");
    const std::uint64_t sweep_size = whole_in(*size, 1, 10'000'000, fail, "parameters.sweep_size");
    const auto shard = it->find("shard");
    if (shard != it->end() && !shard->is_null()) {
        if (!shard->is_object() || !shard->contains("index") || !shard->contains("count") || shard->size() != 2)
            fail("parameters.shard", "is " + shown(*shard) + ", not null or {\"index\": K, \"count\": N}");
        const std::uint64_t count = whole_in((*shard)["count"], 1, 100000, fail, "parameters.shard.count");
        whole_in((*shard)["index"], 1, count, fail, "parameters.shard.index");
    }
    return sweep_size;
}

void check_sources(const Json& j, const Fail& fail) {
    const auto it = j.find("sources");
    if (it == j.end()) return;
    if (!it->is_array()) fail("sources", "is not an array");
    for (size_t s = 0; s < it->size(); ++s) {
        const Json& scene = (*it)[s];
        const std::string where = "sources[" + std::to_string(s) + "]";
        if (!scene.is_object() || !scene.contains("files") || !scene["files"].is_array())
            fail(where, "is not {\"scene\": NAME, \"files\": [...]}");
        text_of(scene, "scene", fail, where);
        for (size_t f = 0; f < scene["files"].size(); ++f) {
            const Json& file = scene["files"][f];
            const std::string at = where + ".files[" + std::to_string(f) + "]";
            if (!file.is_object()) fail(at, "is not {\"path\": P, \"hash\": H}");
            text_of(file, "path", fail, at);
            text_of(file, "hash", fail, at);
        }
    }
}

void check_configurations(const Json& j, std::uint64_t sweep_size, const Fail& fail) {
    const auto columns = j.find("csv_columns");
    if (columns == j.end() || *columns != Json(csv_columns()))
        fail("csv_columns", "are not this shadelab's columns (another version wrote the file, or it was edited)");
    const auto rows = j.find("configurations");
    if (rows == j.end() || !rows->is_array()) fail("configurations", "missing, or not an array");
    std::map<std::string, Kind> kinds;
    for (const Column& c : result_columns()) kinds.emplace(c.field, c.kind);
    std::map<std::string, size_t> ids;
    std::map<std::uint64_t, size_t> indices;
    for (size_t k = 0; k < rows->size(); ++k) {
        const Json& row = (*rows)[k];
        std::string where = "configurations[" + std::to_string(k) + "]";
        if (!row.is_object()) fail(where, "is not an object");
        if (row.contains("id") && row["id"].is_string()) where += " (" + row["id"].get<std::string>() + ")";
        for (const auto& [field, kind] : kinds) {
            const auto it = row.find(field);
            if (it == row.end()) fail(where, "lacks the field \"" + field + "\"");
            check_field(*it, kind, fail, where + "." + field);
        }
        for (const auto& [key, _] : row.items())
            if (!kinds.count(key)) fail(where, "has the field \"" + key + "\", which no bench row has");
        const std::uint64_t index = row["index"];
        if (index >= sweep_size)
            fail(where + ".index", std::to_string(index) + " is not below the sweep's size " + std::to_string(sweep_size));
        const std::string id = row["id"];
        if (auto [it, fresh] = ids.emplace(id, k); !fresh)
            fail(where + ".id", "\"" + id + "\" is also configurations[" + std::to_string(it->second) + "]'s");
        if (auto [it, fresh] = indices.emplace(index, k); !fresh)
            fail(where + ".index", std::to_string(index) + " is also configurations[" + std::to_string(it->second) + "]'s");
    }
}

// FNV-1a, 64 bits: tells two contents of one path apart. Not a defence against a forger, who can
// edit the recorded hash as easily as the file.
std::string content_hash(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot read to record its hash");
    std::uint64_t h = 0xcbf29ce484222325ull;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk), in.gcount() > 0)
        for (std::streamsize i = 0; i < in.gcount(); ++i) h = (h ^ std::uint8_t(chunk[i])) * 0x100000001b3ull;
    if (in.bad()) throw std::runtime_error(path + ": cannot read to record its hash");
    char text[32];
    std::snprintf(text, sizeof text, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
    return text;
}

}  // namespace

Json read_results_file(const std::string& path) {
    const Fail fail{path};
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a folder, not a results.json");
    const scene::BoundedRead file = scene::read_bounded(path, max_results_file_bytes);
    if (file.status == scene::BoundedRead::Status::too_large)
        throw std::runtime_error(path + ": larger than the " + std::to_string(max_results_file_bytes >> 20) +
                                 " MiB a results.json may have");
    if (file.status != scene::BoundedRead::Status::ok)
        throw std::runtime_error(path + ": cannot read (" + std::strerror(file.error) + ")");
    // Before the parser: nlohmann's dump and comparisons recurse, and deep nesting overflows the stack.
    scene::check_json_nesting(file.text, path);
    Json j;
    try {
        j = Json::parse(file.text);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": not JSON (" + std::string(e.what()) + ")");
    }
    if (!j.is_object() || j.value("shadelab_bench", Json()) != Json(1))
        throw std::runtime_error(path + ": not a shadelab bench results.json (no \"shadelab_bench\": 1)");
    check_machine(j, fail);
    const std::uint64_t sweep_size = check_parameters(j, fail);
    check_sources(j, fail);
    check_configurations(j, sweep_size, fail);
    return j;
}

fs::path shard_image(const fs::path& folder, const std::string& relative, const std::string& results_path,
                     const std::string& row_id, const std::string& field) {
    const auto fail = [&](const std::string& problem) -> fs::path {
        throw std::runtime_error(results_path + ": " + row_id + "." + field + ": " + relative + " " + problem);
    };
    if (!is_image_path(relative)) return fail("is not a file name inside images/");
    std::error_code ec;
    if (fs::symlink_status(folder / "images", ec).type() != fs::file_type::directory)
        return fail("is not in a folder: " + (folder / "images").string() + " is missing or a link");
    const fs::path file = folder / relative;
    const fs::file_type type = fs::symlink_status(file, ec).type();
    if (type == fs::file_type::not_found) return fail("is missing from " + folder.string());
    if (type != fs::file_type::regular) return fail("is not a regular file (a link is not followed)");
    return file;
}

Json sweep_sources(const std::vector<std::pair<std::string, std::vector<SourceFile>>>& scene_files) {
    Json out = Json::array();
    for (const auto& [scene, files] : scene_files) {
        Json list = Json::array();
        for (const SourceFile& f : files) list.push_back({{"path", f.label}, {"hash", content_hash(f.path)}});
        out.push_back({{"scene", scene}, {"files", list}});
    }
    return out;
}

}  // namespace bench
