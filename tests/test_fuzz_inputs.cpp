// A bounded fuzz test of the loaders: mutants of the repository's own scenes and glTF/GLB files
// (byte flips, truncations, extreme numbers, huge counts, deep nesting), each loaded in-process.
// Bad input must end in a SceneError; anything else (another exception, a crash, a sanitizer
// report, a hang, a non-finite value in a loaded scene or a rendered pixel) fails the test.
// The same for the other files shadelab reads back: shards' results.json given to bench --merge
// (a std::runtime_error in one line, or a merge whose every row and image passes the checks),
// and viewer scripts (a ScriptError, or events within the script's bounds).
// The seed is fixed, so a failing case number reproduces; the sanitizer build runs more cases.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench/merge.h"
#include "bench/result_columns.h"
#include "bench/results_file.h"
#include "gpu_test_support.h"
#include "scene/scene_file.h"
#include "viewer/script.h"

#ifndef SHADELAB_FUZZ_CASES
#define SHADELAB_FUZZ_CASES 300
#endif

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The environment may override the build's count, the time budget and the seed, to fuzz longer
// by hand: SHADELAB_FUZZ_CASES=100000 SHADELAB_FUZZ_SECONDS=3600 SHADELAB_FUZZ_SEED=7.
long env_or(const char* name, long fallback) {
    const char* env = std::getenv(name);
    return env ? std::atol(env) : fallback;
}
int case_count() { return int(env_or("SHADELAB_FUZZ_CASES", SHADELAB_FUZZ_CASES)); }
// Stop early rather than let a slow machine run past ctest's patience; the count tried is printed.
std::chrono::seconds time_budget() { return std::chrono::seconds(env_or("SHADELAB_FUZZ_SECONDS", 60)); }
std::uint64_t fuzz_seed() { return std::uint64_t(env_or("SHADELAB_FUZZ_SEED", 20261215)); }
// One case taking this long is a hang (a load takes milliseconds, a 16x16 render well under this).
constexpr auto hang_limit = std::chrono::seconds(60);

using test_support::read_bytes;

void write_bytes(const fs::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

struct Seed {
    std::string name;  // file name in the work directory (its extension picks the loader)
    std::vector<unsigned char> bytes;
};

// Aborts the process, naming the case, when one case runs longer than hang_limit.
class Watchdog {
public:
    Watchdog() : thread_([this] { watch(); }) {}
    ~Watchdog() {
        {
            std::lock_guard lock(mutex_);
            done_ = true;
        }
        wake_.notify_one();
        thread_.join();
    }
    void start(std::string what) {
        std::lock_guard lock(mutex_);
        what_ = std::move(what);
        started_ = Clock::now();
    }

private:
    void watch() {
        std::unique_lock lock(mutex_);
        while (!done_) {
            wake_.wait_for(lock, std::chrono::seconds(1));
            if (!done_ && !what_.empty() && Clock::now() - started_ > hang_limit) {
                std::fprintf(stderr, "fuzz: hang (over %llds): %s\n", (long long)hang_limit.count(), what_.c_str());
                std::abort();
            }
        }
    }
    std::mutex mutex_;
    std::condition_variable wake_;
    bool done_ = false;
    std::string what_;
    Clock::time_point started_;
    std::thread thread_;
};

// ---- mutations ----------------------------------------------------------------------------------

using Rng = std::mt19937_64;

std::size_t pick(Rng& rng, std::size_t n) { return n == 0 ? 0 : std::size_t(rng() % n); }

// Numbers a validator must reject or survive: overflow, signed zero, NaN/Infinity text (not JSON),
// integer limits, counts that would allocate gigabytes.
const char* const extremes[] = {
    "1e308",
    "-1e308",
    "1e999",
    "-1e999",
    "5e-324",
    "-0",
    "-0.0",
    "NaN",
    "nan",
    "Infinity",
    "-Infinity",
    "0",
    "1",
    "-1",
    "0.5",
    "2147483647",
    "2147483648",
    "-2147483649",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "-9223372036854775809",
    "1000000",
    "1e9",
    "65535",
    "16384",
    "16385",
    "1e-320",
    "3.4e38",
};

bool is_number_char(unsigned char c) { return std::isdigit(c) || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E'; }

// [begin, end) of a numeric token chosen at random, or none.
bool random_number(Rng& rng, const std::vector<unsigned char>& b, std::size_t& begin, std::size_t& end) {
    std::vector<std::size_t> starts;
    for (std::size_t i = 0; i < b.size(); ++i)
        if ((std::isdigit(b[i]) || b[i] == '-') && (i == 0 || !(std::isalnum(b[i - 1]) || is_number_char(b[i - 1]))))
            starts.push_back(i);
    if (starts.empty()) return false;
    begin = starts[pick(rng, starts.size())];
    end = begin + 1;
    while (end < b.size() && is_number_char(b[end])) ++end;
    return true;
}

void replace(std::vector<unsigned char>& b, std::size_t begin, std::size_t end, const std::string& with) {
    b.erase(b.begin() + std::ptrdiff_t(begin), b.begin() + std::ptrdiff_t(end));
    b.insert(b.begin() + std::ptrdiff_t(begin), with.begin(), with.end());
}

// One random mutation of JSON text (or any bytes); appends what it did to `log`.
void mutate(Rng& rng, std::vector<unsigned char>& b, std::string& log) {
    const std::size_t at = pick(rng, b.size());
    switch (pick(rng, 10)) {
        case 0:
            if (b.empty()) break;
            b[at] ^= std::uint8_t(1u << pick(rng, 8));
            log += " flip@" + std::to_string(at);
            break;
        case 1: {
            static const char punct[] = "{}[]\",:0-.eE\\ \n\x7f";
            if (b.empty()) break;
            b[at] = rng() % 2 ? std::uint8_t(punct[pick(rng, sizeof punct - 1)]) : std::uint8_t(rng());
            log += " byte@" + std::to_string(at);
            break;
        }
        case 2:
            b.resize(at);
            log += " truncate@" + std::to_string(at);
            break;
        case 3: {
            const std::size_t n = std::min(b.size() - std::min(at, b.size()), 1 + pick(rng, 16));
            b.erase(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + n));
            log += " erase@" + std::to_string(at);
            break;
        }
        case 4: {
            const std::size_t n = std::min(b.size() - std::min(at, b.size()), 1 + pick(rng, 64));
            const std::vector<unsigned char> copy(b.begin() + std::ptrdiff_t(at), b.begin() + std::ptrdiff_t(at + n));
            b.insert(b.begin() + std::ptrdiff_t(pick(rng, b.size() + 1)), copy.begin(), copy.end());
            log += " duplicate@" + std::to_string(at);
            break;
        }
        case 5:
        case 6: {  // twice as likely: numbers are where validation lives
            std::size_t begin, end;
            if (!random_number(rng, b, begin, end)) break;
            const std::string with = extremes[pick(rng, std::size(extremes))];
            replace(b, begin, end, with);
            log += " number@" + std::to_string(begin) + "=" + with;
            break;
        }
        case 7: {  // a number becomes a deeply nested array around it
            std::size_t begin, end;
            if (!random_number(rng, b, begin, end)) break;
            static const std::size_t depths[] = {2, 200, 255, 256, 257, 1000, 20000};
            const std::size_t depth = depths[pick(rng, std::size(depths))];
            replace(b, begin, end, std::string(depth, '[') + "1" + std::string(depth, ']'));
            log += " nest@" + std::to_string(begin) + "x" + std::to_string(depth);
            break;
        }
        case 8: {  // deep "extras" in an object: tinygltf converts extras recursively
            std::vector<std::size_t> objects;
            for (std::size_t i = 0; i < b.size(); ++i)
                if (b[i] == '{') objects.push_back(i);
            if (objects.empty()) break;
            const std::size_t object = objects[pick(rng, objects.size())];
            const std::size_t depth = rng() % 2 ? 20000 : 255;
            replace(b, object + 1, object + 1, "\"extras\": " + std::string(depth, '[') + std::string(depth, ']') + ", ");
            log += " extras@" + std::to_string(object) + "x" + std::to_string(depth);
            break;
        }
        case 9: {  // an ordinary number elsewhere: an index, a count or a size that still parses
            std::size_t begin, end;
            if (!random_number(rng, b, begin, end)) break;
            const std::string with =
                rng() % 2 ? std::to_string(pick(rng, 10)) : std::to_string(double(rng() % 2001) / 100.0 - 10.0);
            replace(b, begin, end, with);
            log += " number@" + std::to_string(begin) + "=" + with;
            break;
        }
    }
}

// GLB: half the time the JSON chunk is mutated as text and the container rebuilt with consistent
// lengths (so the mutation reaches the JSON); otherwise the raw bytes are mutated.
void mutate_glb(Rng& rng, std::vector<unsigned char>& b, std::string& log) {
    std::uint32_t json_length = 0;
    if (b.size() >= 20) std::memcpy(&json_length, b.data() + 12, 4);
    if (rng() % 2 || b.size() < 20 || 20 + std::uint64_t(json_length) > b.size()) {
        mutate(rng, b, log);
        return;
    }
    std::vector<unsigned char> json(b.begin() + 20, b.begin() + 20 + json_length);
    const std::vector<unsigned char> rest(b.begin() + 20 + json_length, b.end());
    log += " json:";
    mutate(rng, json, log);
    while (json.size() % 4 != 0) json.push_back(' ');
    b.resize(12);
    const std::uint32_t length = std::uint32_t(20 + json.size() + rest.size());
    const std::uint32_t chunk = std::uint32_t(json.size()), type = 0x4E4F534Au;  // "JSON"
    std::memcpy(b.data() + 8, &length, 4);
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(&chunk), reinterpret_cast<const unsigned char*>(&chunk) + 4);
    b.insert(b.end(), reinterpret_cast<const unsigned char*>(&type), reinterpret_cast<const unsigned char*>(&type) + 4);
    b.insert(b.end(), json.begin(), json.end());
    b.insert(b.end(), rest.begin(), rest.end());
}

// ---- the loop -----------------------------------------------------------------------------------

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What validation promises of a scene it accepts: every number the renderer reads is finite.
std::string non_finite_field(const scene::Scene& s) {
    if (!finite(s.camera.position) || !finite(s.camera.target) || !finite(s.camera.up)) return "camera";
    if (!finite(s.background) || !finite(s.shading.ambient) || !finite(s.fog.color)) return "colours";
    for (const scene::Object& o : s.objects) {
        if (!finite(o.translation) || !finite(o.rotation_deg) || !finite(o.scale)) return "object " + o.name;
        if (o.matrix)
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r)
                    if (!std::isfinite((*o.matrix)[c][r])) return "object matrix " + o.name;
        if (o.mesh) {
            for (const auto& p : o.mesh->positions)
                if (!finite(p)) return "mesh positions " + o.name;
            for (const auto& n : o.mesh->normals)
                if (!finite(n)) return "mesh normals " + o.name;
        }
    }
    for (const scene::PointLight& l : s.point_lights)
        if (!finite(l.position) || !finite(l.color)) return "point light";
    for (const scene::DirectionalLight& l : s.directional_lights)
        if (!finite(l.direction) || !finite(l.color)) return "directional light";
    for (const scene::Texture& t : s.textures)
        for (float x : t.rgba)
            if (!std::isfinite(x)) return "texture " + t.name;
    return "";
}

struct Counts {
    int tried = 0, rejected = 0, loaded = 0;
};

class FuzzInputs : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("shadelab_fuzz_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
        // Scenes may name files beside them ("gltf": "textured_quad.gltf"): copy every seed into one
        // folder, where each mutant is written next to the originals.
        const fs::path source = SHADELAB_SOURCE_DIR;
        for (const char* folder : {"tests/scenes", "tests/gltf", "assets"})
            for (const auto& entry : fs::directory_iterator(source / folder)) {
                if (!entry.is_regular_file()) continue;  // a folder (assets/stress/): scenes of kinds seeded already
                fs::copy_file(entry.path(), dir_ / entry.path().filename(), fs::copy_options::overwrite_existing);
                seeds_.push_back({entry.path().filename().string(), read_bytes(entry.path())});
            }
        std::sort(seeds_.begin(), seeds_.end(), [](const Seed& a, const Seed& b) { return a.name < b.name; });
        ASSERT_GE(seeds_.size(), 10u);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }

    // Loads `count` mutants (fewer if the time budget runs out); `accepted` sees each scene that
    // loaded, with its case name. Failures name the case, which the fixed seed reproduces.
    Counts run(int count, const std::function<void(const scene::Scene&, const std::string&)>& accepted) {
        Rng rng(fuzz_seed());
        Watchdog watchdog;
        Counts n;
        const auto deadline = Clock::now() + time_budget();
        for (int i = 0; i < count && Clock::now() < deadline; ++i) {
            const Seed& seed = seeds_[pick(rng, seeds_.size())];
            std::vector<unsigned char> bytes = seed.bytes;
            const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
            std::string log;
            // Mostly one mutation, so that some mutants still load and reach validation and rendering.
            const std::size_t mutations = rng() % 2 ? 1 : 2 + pick(rng, 2);
            for (std::size_t k = 0; k < mutations; ++k) (glb ? mutate_glb : mutate)(rng, bytes, log);
            const fs::path path = dir_ / ("mutant" + fs::path(seed.name).extension().string());
            write_bytes(path, bytes);
            const std::string what = "case " + std::to_string(i) + " (" + seed.name + ":" + log + ")";
            watchdog.start(what);
            ++n.tried;
            try {
                const scene::Scene s = scene::load_scene_file(path.string());
                ++n.loaded;
                const std::string bad = non_finite_field(s);
                EXPECT_EQ(bad, "") << what << ": accepted a non-finite value";
                accepted(s, what);
            } catch (const scene::SceneError& e) {
                ++n.rejected;
                const std::string msg = e.what();
                EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": error is not one line: " << msg;
            } catch (const std::exception& e) {
                ADD_FAILURE() << what << ": not a SceneError: " << e.what();
            }
            if (HasFailure()) {
                const fs::path kept = fs::temp_directory_path() /
                                      ("shadelab_fuzz_failure_" + std::to_string(::getpid()) + path.extension().string());
                write_bytes(kept, bytes);
                ADD_FAILURE() << "stopped at the first failing case; its input is kept as " << kept.string();
                break;
            }
        }
        return n;
    }

    fs::path dir_;
    std::vector<Seed> seeds_;
};

TEST_F(FuzzInputs, MutatedFilesLoadOrFailWithASceneError) {
    const Counts n = run(case_count(), [](const scene::Scene&, const std::string&) {});
    std::printf("fuzz: %d mutated files tried: %d rejected with a SceneError, %d loaded\n", n.tried, n.rejected, n.loaded);
    EXPECT_GT(n.rejected, 0);
    EXPECT_GT(n.loaded, 0);
}

// The same mutants; a sample of those that load is rendered at 16x16 by every method in turn.
TEST_F(FuzzInputs, SampleOfLoadedMutantsRendersFinitePixels) {
    const int max_renders = std::max(6, case_count() / 50);
    int renders = 0, skipped = 0;
    const render::Method methods[] = {render::Method::deferred,  render::Method::deferred_naive,
                                      render::Method::reference, render::Method::flat,
                                      render::Method::gouraud,   render::Method::forward_phong};
    const Counts n = run(case_count(), [&](const scene::Scene& loaded_scene, const std::string& what) {
        if (renders >= max_renders) return;
        // A mutated count can ask for a million lights: valid, but minutes of lavapipe time, not a test.
        std::size_t lights = loaded_scene.point_lights.size();
        for (const scene::LightGenerator& g : loaded_scene.light_generators) lights += std::size_t(g.count);
        if (lights > 4096) {
            ++skipped;
            return;
        }
        scene::Scene s = loaded_scene;
        s.width = s.height = 16;
        const render::Method method = methods[renders++ % std::size(methods)];
        const render::Frame frame = test_support::gpu().renderer->render(scene::prepare(s), {method});
        const auto bad = std::find_if(frame.color.begin(), frame.color.end(), [](float x) { return !std::isfinite(x); });
        EXPECT_EQ(bad, frame.color.end()) << what << ": " << render::method_name(method) << " rendered a non-finite value";
    });
    if (renders > 0) {
        EXPECT_EQ(test_support::gpu().ctx->validation->errors, 0) << "Vulkan validation errors";
    }
    std::printf("fuzz: %d mutated files tried, %d loaded, %d rendered at 16x16 (%d skipped: over 4096 lights)\n", n.tried,
                n.loaded, renders, skipped);
    EXPECT_GT(renders, 0);
}

// ---- bench --merge over mutated shards ----------------------------------------------------------

// A valid shard of a sweep of `sweep_size` rows in `shards` shards, each row's fields of their
// kind (bench/result_columns.h), its images written beside it.
nlohmann::json synthetic_shard(int index, int shards, int sweep_size, const fs::path& folder) {
    using bench::Kind;
    nlohmann::json rows = nlohmann::json::array();
    fs::create_directories(folder / "images");
    for (int k = index - 1; k < sweep_size; k += shards) {
        nlohmann::json row;
        const std::string id = "scene/row-" + std::to_string(k);
        for (const bench::Column& c : bench::result_columns()) {
            nlohmann::json& v = row[c.field];
            switch (c.kind) {
                case Kind::text: v = c.field == "id" ? id : "text"; break;
                case Kind::optional_text: v = nullptr; break;
                case Kind::whole: v = c.field == "index" ? k : 3; break;
                case Kind::count: v = 0; break;
                case Kind::number: v = 0.5; break;
                case Kind::pass_times: v = {{"median", 1.0}, {"min", 0.5}, {"max", 2.0}}; break;
                case Kind::image: v = "images/row-" + std::to_string(k) + "-" + c.field + ".png"; break;
            }
            if (c.kind == Kind::image) write_bytes(folder / v.get<std::string>(), {'p', 'n', 'g'});
        }
        rows.push_back(row);
    }
    return {{"shadelab_bench", 1},
            {"machine", {{"device", "d"}, {"driver", "v"}, {"cpu", "c"}, {"commit", "abc1234"}, {"date", "today"}}},
            {"parameters", {{"sweep_size", sweep_size}, {"shard", {{"index", index}, {"count", shards}}}}},
            {"sources", nlohmann::json::array({{{"scene", "scene"}, {"files", {{{"path", "s.json"}, {"hash", "h"}}}}}})},
            {"csv_columns", bench::csv_columns()},
            {"configurations", rows}};
}

// Values a reader must refuse or survive where any field is.
const nlohmann::json hostile_values[] = {nullptr,
                                         -1,
                                         2.5,
                                         1e308,
                                         1099511627776.0,
                                         "",
                                         ".",
                                         "..",
                                         "images",
                                         "images/",
                                         "../escape.png",
                                         "/etc/hostname",
                                         "images/../x",
                                         "images/a/b",
                                         true,
                                         nlohmann::json::array(),
                                         nlohmann::json::object(),
                                         "NaN",
                                         0,
                                         4};

// One structural mutation of a parsed results.json: a field replaced, removed or added, a row
// duplicated or dropped; appends what it did to `log`.
void mutate_results(Rng& rng, nlohmann::json& j, std::string& log) {
    nlohmann::json& rows = j["configurations"];
    if (!rows.is_array()) return;  // an earlier mutation replaced it
    const auto any_field = [&](nlohmann::json& object) -> nlohmann::json* {
        if (!object.is_object() || object.empty()) return nullptr;
        auto it = object.begin();
        std::advance(it, std::ptrdiff_t(pick(rng, object.size())));
        log += " " + it.key();
        return &*it;
    };
    nlohmann::json* target = nullptr;
    switch (pick(rng, 6)) {
        case 0:
        case 1: target = rows.empty() ? nullptr : any_field(rows[pick(rng, rows.size())]); break;
        case 2: target = any_field(j); break;
        case 3: target = any_field(j["parameters"]); break;
        case 4:
            if (rows.empty()) break;
            if (rng() % 2) {
                rows.push_back(rows[pick(rng, rows.size())]);
                log += " duplicate row";
            } else {
                rows.erase(rows.begin() + std::ptrdiff_t(pick(rng, rows.size())));
                log += " drop row";
            }
            return;
        case 5:
            if (rows.empty()) break;
            if (rng() % 2)
                rows[pick(rng, rows.size())]["extra"] = 1;
            else
                rows[pick(rng, rows.size())].erase("rmse");
            log += " extra or missing column";
            return;
    }
    if (!target) return;
    if (target->is_object() && rng() % 2) {  // a level deeper: the shard's index, a pass time's median
        target = any_field(*target);
        if (!target) return;
    }
    const nlohmann::json& with = hostile_values[pick(rng, std::size(hostile_values))];
    *target = with;
    log += "=" + with.dump();
}

class FuzzMerge : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("shadelab_fuzz_merge_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        for (int k = 1; k <= 2; ++k) shards_.push_back(synthetic_shard(k, 2, 6, dir_ / ("s" + std::to_string(k))));
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    void write(int k, const std::string& text) const {
        const std::string t = text;
        write_bytes(dir_ / ("s" + std::to_string(k)) / "results.json", {t.begin(), t.end()});
    }
    std::vector<std::string> folders() const { return {(dir_ / "s1").string(), (dir_ / "s2").string()}; }
    // What --merge does before it writes: the merge, then every row's images found.
    size_t merge_and_find_images() const {
        const bench::MergedShards m = bench::merge_shards(folders());
        for (size_t r = 0; r < m.folders.size(); ++r) {
            const nlohmann::json& row = m.results["configurations"][r];
            for (const char* key : {"image", "error_map", "truth_image"}) {
                const fs::path file = bench::shard_image(m.folders[r], row[key], m.folders[r] + "/results.json",
                                                         row["id"].get<std::string>(), key);
                // Inside the shard's images/, whatever the row said.
                EXPECT_EQ(file.parent_path().lexically_normal(), (fs::path(m.folders[r]) / "images").lexically_normal())
                    << file;
            }
        }
        return m.results["configurations"].size();
    }

    fs::path dir_;
    std::vector<nlohmann::json> shards_;
};

TEST_F(FuzzMerge, MutatedShardsMergeWholeOrFailInOneLine) {
    write(1, shards_[0].dump());
    write(2, shards_[1].dump());
    ASSERT_EQ(merge_and_find_images(), 6u) << "the unmutated shards must merge";
    Rng rng(fuzz_seed());
    int tried = 0, refused = 0, merged = 0;
    const auto deadline = Clock::now() + time_budget();
    for (int i = 0; i < case_count() && Clock::now() < deadline; ++i, ++tried) {
        const int victim = 1 + int(pick(rng, 2));
        std::string log, text;
        if (rng() % 3 == 0) {  // bytes: what a truncated or corrupted file looks like
            const std::string dumped = shards_[size_t(victim - 1)].dump(1);
            std::vector<unsigned char> bytes(dumped.begin(), dumped.end());
            mutate(rng, bytes, log);
            text.assign(bytes.begin(), bytes.end());
        } else {
            nlohmann::json j = shards_[size_t(victim - 1)];
            for (size_t m = 0, n = 1 + pick(rng, 2); m < n; ++m) mutate_results(rng, j, log);
            text = j.dump();
        }
        write(victim, text);
        write(3 - victim, shards_[size_t(2 - victim)].dump());
        const std::string what = "case " + std::to_string(i) + " (shard " + std::to_string(victim) + ":" + log + ")";
        try {
            const size_t rows = merge_and_find_images();
            ++merged;
            EXPECT_EQ(rows, 6u) << what << ": merged, but not the whole sweep";
        } catch (const std::runtime_error& e) {
            ++refused;
            const std::string msg = e.what();
            EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": not one line: " << msg;
            EXPECT_TRUE(msg.find("/results.json") != std::string::npos || msg.starts_with("--merge"))
                << what << ": names no file: " << msg;
        } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": not a runtime_error with a message of ours: " << e.what();
        }
        if (HasFailure()) break;
    }
    std::printf("fuzz: %d mutated shards tried: %d refused, %d merged whole\n", tried, refused, merged);
    EXPECT_GT(refused, 0);
}

// ---- viewer scripts ------------------------------------------------------------------------------

TEST(FuzzScript, MutatedScriptsParseWithinTheirBoundsOrFailInOneLine) {
    const std::string seed =
        "# every event\n0 key P\n1 hold W 30\n2 drag left -45 12.5\n2 drag middle 3 4 shift\n3 wheel -2.5\n"
        "4 resize 320 180\n5 resize 0 0\n6 screenshot out/shot\n7 memory\n";
    ASSERT_EQ(viewer::parse_script(seed, "seed.txt").size(), 9u);
    Rng rng(fuzz_seed());
    int tried = 0, refused = 0, parsed = 0;
    for (int i = 0; i < case_count() * 10; ++i, ++tried) {
        std::vector<unsigned char> bytes(seed.begin(), seed.end());
        std::string log;
        for (size_t m = 0, n = 1 + pick(rng, 3); m < n; ++m) mutate(rng, bytes, log);
        const std::string what = "case " + std::to_string(i) + " (" + log + ")";
        try {
            using Kind = viewer::ScriptEvent::Kind;
            for (const viewer::ScriptEvent& e : viewer::parse_script({bytes.begin(), bytes.end()}, "mutant.txt")) {
                const bool within =
                    e.frame >= 0 && e.frame <= viewer::max_script_frame &&
                    (e.kind != Kind::hold || (e.frames >= 1 && e.frames <= viewer::max_script_frame)) &&
                    (e.kind != Kind::drag ||
                     (std::abs(e.dx) <= viewer::max_script_drag && std::abs(e.dy) <= viewer::max_script_drag)) &&
                    (e.kind != Kind::wheel || std::abs(e.dx) <= viewer::max_script_wheel) &&
                    (e.kind != Kind::resize || (e.width >= 0 && e.height >= 0 && e.width <= 16384 && e.height <= 16384));
                EXPECT_TRUE(within) << what << ": frame " << e.frame << ", event " << int(e.kind) << " (" << e.frames
                                    << ", " << e.dx << ", " << e.dy << ", " << e.width << "x" << e.height << ")";
            }
            ++parsed;
        } catch (const viewer::ScriptError& e) {
            ++refused;
            const std::string msg = e.what();
            EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": not one line: " << msg;
            EXPECT_TRUE(msg.starts_with("mutant.txt:")) << what << ": names no line: " << msg;
        } catch (const std::exception& e) {
            ADD_FAILURE() << what << ": not a ScriptError: " << e.what();
        }
        if (HasFailure()) break;
    }
    std::printf("fuzz: %d mutated scripts tried: %d refused, %d parsed\n", tried, refused, parsed);
    EXPECT_GT(refused, 0);
    EXPECT_GT(parsed, 0);
}

}  // namespace
