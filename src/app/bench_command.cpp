// shadelab bench: the offline benchmark of many lights, speed against accuracy.
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "app/bench_common.h"
#include "app/cli.h"
#include "app/commands.h"
#include "bench/compare.h"
#include "bench/merge.h"
#include "bench/result_columns.h"
#include "bench/results_file.h"
#include "bench/roofline.h"
#include "bench/sweep.h"
#include "gpu/context.h"
#include "io/json_file.h"
#include "io/output_dir.h"
#include "scene/default_scene.h"
#include "scene/lights.h"
#include "scene/message_format.h"
#include "scene/scene_budget.h"
#include "scene/scene_file.h"

namespace app {

std::string bench_help() {
    return "usage: shadelab bench [flags]\n"
           "       shadelab bench --compare A/results.json B/results.json\n"
           "       shadelab bench --merge DIR... [--out DIR] [--no-report]\n"
           "\n"
           "Renders every configuration of a sweep, times each pass with GPU timestamps (median of\n"
           "--frames after a warm-up) and measures its error against the ground truth: the CPU double\n"
           "model on the exact analytic geometry, ray-cast at the pixel centres. The default sweep has\n"
           "five scenes, each with its own size, lights and methods (README.md): the default scene,\n"
           "assets/many_lights.json with ranges and at full reach, assets/narrow_highlights.json and\n"
           "assets/area_lights.json (whose --lights are the samples of each area light); about 3 min\n"
           "on 2 cores. The flags below replace that setting in every scene.\n"
           "\n"
           "  --scene FILE         a sweep of this one scene (at the default scene's settings)\n"
           "  --scenes LIST        of the default sweep's scenes, only these: default,many_lights,\n"
           "                       many_lights_full_reach,narrow_highlights,area_lights; and of the\n"
           "                       stress scenes of assets/stress/ (each at its own lights, 640x360,\n"
           "                       deferred-naive, deferred and deferred-tree at E 0.05), 'stress' for\n"
           "                       all or by name: stress_clusters,stress_near_light,\n"
           "                       stress_intensities_line,stress_glossy_phong,stress_glossy_blinn,\n"
           "                       stress_terminator_fog (about 7 min together); or 'area'\n"
           "                       alone: how many point lights the area lights of\n"
           "                       assets/area_lights.json and assets/emissive_panels.json (a glTF's\n"
           "                       emissive triangles) need, each method's time and error against their\n"
           "                       integrals (--lights: the samples per area light, default 16..16384;\n"
           "                       --cutoff, --error, --methods, --size, --frames apply) into\n"
           "                       DIR/area_lights.json, area_lights.csv, images/ and, by\n"
           "                       tools/area_report.py, report.html (FLIP, the chart); or 'scale' alone:\n"
           "                       each pass's time and the peak memory of assets/many_lights.json at full\n"
           "                       reach as the light count grows (--lights, default 1024..1000000;\n"
           "                       deferred-tree at --error, default 1.0, and deferred-naive up to 16384),\n"
           "                       each image checked on --check-pixels K sampled pixels (default 256)\n"
           "                       against the CPU double model, the log-log slope of each pass's time;\n"
           "                       into DIR/scale.json, scale.csv and, by tools/scale_report.py, the\n"
           "                       chart and report.html (about 6 min on 2 cores)\n"
           "  --methods LIST       comma-separated, from:\n"
           "                       " +
           render::method_names(",") + "\n" +
           "  --lights LIST        point-light counts\n"
           "  --tessellation LIST  tessellation of every object\n"
           "  --cutoff LIST        accuracy targets for the tiled method (deferred)\n"
           "  --error LIST         deferred-tree's per-pixel bounds E (at cutoff 0)\n"
           "  --tree-min-lights N  deferred-tree: below N point lights, every light exactly, by\n"
           "                       deferred-naive's passes (a row's tree_shading says so); default the\n"
           "                       scene's attenuation.tree_min_lights, else " +
           std::to_string(scene::default_tree_min_lights) +
           "; 0: always cut\n"
           "  --density D          instead of --cutoff: per light count, the cutoff that leaves about D\n"
           "                       lights in range of a surface point, for every method\n"
           "  --size WxH           image size\n"
           "  --frames N           timed frames per configuration; default 3\n"
           "  --animate N          instead of --frames: N frames of the lights' motion (the generators'\n"
           "                       motion, docs/scene-format.md), 1/30 s apart and ending at the scene's\n"
           "                       time, which the ground truth shows; each frame uploads its lights and\n"
           "                       deferred-tree refits its light tree to them on the GPU (the\n"
           "                       light_tree_build pass). Lights that stand still are refitted all the\n"
           "                       same (a warning says so). With --scenes scale: the study's lights\n"
           "                       drift (at up to 2 units/s), its pixels checked on the last frame\n"
           "  --device NAME        Vulkan device whose name contains NAME\n"
           "  --out DIR            default: out/bench\n"
           "  --quick              a seconds-long sweep (tests)\n"
           "  --shard K/N          only every N-th configuration, from the K-th (1 <= K <= N): run the N\n"
           "                       shards anywhere, then join them with --merge\n"
           "  --merge DIR...       join the shards' output folders into one (results, images, report)\n"
           "  --no-report          skip tools/report.py (FLIP, charts, report.html)\n"
           "  --roofline           instead of the sweep: the compute ceilings of the lighting pass on this\n"
           "                       device (the model with lights in registers, and an FMA loop) at --size\n"
           "                       and the first --lights count; writes DIR/roofline.json (a sweep with\n"
           "                       deferred methods measures them too, at 32 lights, into results.json)\n"
           "  --validate           validation layers on (timings then mean little); errors fail the run\n"
           "  --check-pixels K     --scenes scale only: the sampled reference's pixels (default 256)\n"
           "  --max-memory S       memory a configuration may take (e.g. 2G); default: half the memory\n"
           "                       available; checked for the largest configuration before the sweep\n"
           "\n"
           "DIR receives results.csv, results.json, images/, and (with the Python part installed by\n"
           "tools/setup_report.sh) charts/ and report.html. docs/bench-results.md lists the columns.\n";
}

namespace {

// Lights per pixel of the ceilings measured with a sweep: the many-lights benchmark's density.
constexpr int ceiling_lights = 32;

std::string format_duration(double seconds) {
    const int s = int(std::lround(seconds));
    char text[32];
    if (s >= 60)
        std::snprintf(text, sizeof(text), "%dm%02ds", s / 60, s % 60);
    else
        std::snprintf(text, sizeof(text), "%ds", s);
    return text;
}

// One line per configuration on stderr; redrawn in place on a terminal. The ETA weighs each
// configuration by its light count: the all-lights methods' time grows with it.
class ProgressBar {
public:
    explicit ProgressBar(const std::vector<bench::Configuration>& configs)
        : tty_(isatty(fileno(stderr))), start_(std::chrono::steady_clock::now()) {
        for (const bench::Configuration& c : configs) cost_.push_back(16.0 + c.lights);
    }
    void update(size_t done, size_t total, const std::string& label) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        double spent = 0, left = 0;
        for (size_t k = 0; k < cost_.size(); ++k) (k < done ? spent : left) += cost_[k];
        const std::string eta = done > 0 ? "ETA " + format_duration(elapsed / spent * left) : "ETA ?";
        const int width = 24, filled = int(width * done / std::max<size_t>(total, 1));
        std::fprintf(stderr, "%s[%s%s] %zu/%zu %-34s %s%s", tty_ ? "\r" : "", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), done + 1, total, label.c_str(), eta.c_str(),
                     tty_ ? "   " : "\n");
        std::fflush(stderr);
    }
    void finish() {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        std::fprintf(stderr, "%sshadelab bench: %s\n", tty_ ? "\n" : "", ("done in " + format_duration(elapsed)).c_str());
    }

private:
    bool tty_;
    std::chrono::steady_clock::time_point start_;
    std::vector<double> cost_;
};

// B relative to A, per configuration present in both (bench/compare.h), as a table on stdout.
int compare(const std::string& a_path, const std::string& b_path) {
    const bench::Comparison c = bench::compare_results(bench::read_results_file(a_path), bench::read_results_file(b_path));
    std::printf("%-36s %12s %12s %9s %12s %12s\n", "configuration", "A total ms", "B total ms", "B/A", "A rmse", "B rmse");
    for (const bench::ComparedRow& r : c.rows)
        std::printf("%-36s %12.3f %12.3f %8.3fx %12.3g %12.3g\n", r.id.c_str(), r.a_total_ms, r.b_total_ms,
                    r.b_total_ms / r.a_total_ms, r.a_rmse, r.b_rmse);
    std::printf("%zu configurations in both (A: %s on %s; B: %s on %s)\n", c.rows.size(), c.a_commit.c_str(),
                c.a_device.c_str(), c.b_commit.c_str(), c.b_device.c_str());
    if (c.rows.empty()) {
        std::fprintf(stderr,
                     "shadelab bench: --compare: no configuration id of %s is in %s (%zu and %zu rows): nothing "
                     "to compare\n",
                     b_path.c_str(), a_path.c_str(), c.b_rows, c.a_rows);
        return 1;
    }
    return 0;
}

nlohmann::json roofline_json(const bench::Roofline& r) {
    return {{"width", r.width},   {"height", r.height},      {"lights", r.lights},
            {"frames", r.frames}, {"phong_ms", r.phong_ms},  {"phong_evaluations_per_s", r.phong_evaluations_per_s},
            {"fma_ms", r.fma_ms}, {"fma_per_s", r.fma_per_s}};
}

void print_roofline(FILE* to, const gpu::Context& ctx, const bench::Roofline& r) {
    std::fprintf(to, "%s, %dx%d, %d lights per pixel, median of %d dispatches:\n", ctx.device_name().c_str(), r.width,
                 r.height, r.lights, r.frames);
    std::fprintf(to, "  phong.glsl, lights in registers: %8.2f ms  %7.3f G evaluations/s (arithmetic ceiling)\n",
                 r.phong_ms, r.phong_evaluations_per_s * 1e-9);
    std::fprintf(to, "  plain FMA loop:                  %8.2f ms  %7.3f G FMA/s\n", r.fma_ms, r.fma_per_s * 1e-9);
}

scene::Scene preset_scene(const bench::ScenePreset& p, const scene::MemoryBudget& budget = {}) {
    return p.scene_file ? scene::load_scene_file(*p.scene_file, budget) : scene::default_scene();
}

// results.json's "sources": each scene's files with their hashes, named as on any machine (the
// scene file by its label, what it pulls in relative to it), so that shards run from different
// checkouts still match while different contents do not.
nlohmann::json scene_sources(const bench::SweepOptions& o, const std::vector<scene::Scene>& loaded) {
    std::vector<std::pair<std::string, std::vector<bench::SourceFile>>> scenes;
    for (size_t k = 0; k < o.scenes.size(); ++k) {
        const bench::ScenePreset& p = o.scenes[k];
        const scene::Scene& s = loaded[k];
        std::vector<bench::SourceFile>& files = scenes.emplace_back(p.name, std::vector<bench::SourceFile>()).second;
        for (const std::string& f : s.files) {
            const std::filesystem::path beside = std::filesystem::path(s.files.front()).parent_path();
            files.push_back(
                {files.empty() ? p.scene_label : std::filesystem::path(f).lexically_relative(beside).string(), f});
        }
    }
    return bench::sweep_sources(scenes);
}

// Each scene's largest configuration (most lights, finest tessellation) against the budget,
// before the device opens: the sweep would meet it only after the smaller configurations ran.
void check_sweep_budget(const bench::SweepOptions& o, const std::vector<scene::Scene>& loaded,
                        const scene::MemoryBudget& budget, bool size_given) {
    for (size_t k = 0; k < o.scenes.size(); ++k) {
        const bench::ScenePreset& p = o.scenes[k];
        scene::Scene s = loaded[k];
        s.width = p.width;
        s.height = p.height;
        const int lights = *std::max_element(p.lights.begin(), p.lights.end());
        if (p.area_samples) {
            if (uint64_t(lights) * s.area_lights.size() > scene::max_generated_lights)
                throw CliError("--lights: " + std::to_string(lights) + " samples for each of " + p.scene_label + "'s " +
                               std::to_string(s.area_lights.size()) + " area lights are more than the " +
                               std::to_string(scene::max_generated_lights) + " generated lights a scene may have");
            for (scene::AreaLight& a : s.area_lights) a.samples = lights;
        } else {
            scene::replace_lights(s, lights);
        }
        const int tessellation = *std::max_element(p.tessellation.begin(), p.tessellation.end());
        for (scene::Object& object : s.objects) object.tessellation = tessellation;
        const bool lists = std::any_of(p.methods.begin(), p.methods.end(), render::uses_tile_lists);
        scene::check_scene_budget(s, budget, lists, size_given ? "--size" : s.source + ": image");
    }
}

bool has_compute_lighting(const bench::ScenePreset& p) {
    return std::any_of(p.methods.begin(), p.methods.end(), [](render::Method m) {
        return m == render::Method::deferred || m == render::Method::deferred_naive;
    });
}

int roofline(const gpu::Context& ctx, const bench::SweepOptions& o, const std::string& out) {
    const bench::ScenePreset& p = o.scenes.front();
    const int lights = p.lights.front() > 0 ? p.lights.front() : 64;
    const bench::Roofline r = bench::measure_roofline(ctx, preset_scene(p), p.width, p.height, lights, o.frames);
    print_roofline(stdout, ctx, r);
    std::filesystem::create_directories(out);
    nlohmann::json j = {{"device", ctx.device_name()}, {"driver", ctx.driver_info}};
    j.update(roofline_json(r));
    io::write_json(out + "/roofline.json", j);
    return 0;
}

// "K/N" with 1 <= K <= N <= 100000.
std::pair<int, int> parse_shard(const std::string& text) {
    const auto slash = text.find('/');
    const auto whole = [](const std::string& t, int& v) {
        if (t.empty() || t.size() > 6 || !std::all_of(t.begin(), t.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
            return false;
        v = std::stoi(t);
        return true;
    };
    int k = 0, n = 0;
    if (slash == std::string::npos || !whole(text.substr(0, slash), k) || !whole(text.substr(slash + 1), n) || n > 100000)
        throw CliError("--shard: '" + text + "' is not K/N (two whole numbers, e.g. 2/3)");
    if (k < 1 || k > n) throw CliError("--shard: '" + text + "' needs 1 <= K <= N");
    return {k, n};
}

// The flags that set one field of every scene preset.
void apply_scene_flags(const Flags& flags, bench::SweepOptions& o) {
    if (flags.has("scene") && flags.has("scenes")) throw CliError("--scene and --scenes: give one of them");
    if (auto names = flags.text("scenes")) {
        // The default sweep's scenes and the stress scenes, by name; "stress": every stress scene.
        std::vector<bench::ScenePreset> all = o.scenes, kept;
        const std::vector<bench::ScenePreset> stress = bench::stress_presets(o.quick, SHADELAB_SOURCE_DIR "/assets");
        all.insert(all.end(), stress.begin(), stress.end());
        std::string known;
        for (const bench::ScenePreset& p : all) known += (known.empty() ? "" : ",") + p.name;
        const auto keep = [&](const bench::ScenePreset& p) {
            if (std::any_of(kept.begin(), kept.end(), [&](const auto& k) { return k.name == p.name; }))
                throw CliError("--scenes: '" + p.name + "' is given twice");
            kept.push_back(p);
        };
        std::stringstream items(*names);
        for (std::string item; std::getline(items, item, ',');) {
            if (item == "stress") {
                for (const bench::ScenePreset& p : stress) keep(p);
                continue;
            }
            const auto it = std::find_if(all.begin(), all.end(), [&](const auto& p) { return p.name == item; });
            if (it == all.end()) throw CliError("--scenes: '" + item + "' is not one of " + known + ",stress");
            keep(*it);
        }
        o.scenes = kept;
    }
    if (auto file = flags.text("scene")) {
        bench::ScenePreset p = o.scenes.front();  // the default scene's settings
        p.scene_file = *file;
        p.scene_label = *file;
        p.name = std::filesystem::path(*file).stem().string();
        if (p.name.empty()) p.name = "scene";
        o.scenes = {p};
    }
    for (bench::ScenePreset& p : o.scenes) {
        if (auto m = flags.text("methods")) {
            p.methods.clear();
            std::stringstream items(*m);
            for (std::string item; std::getline(items, item, ',');) {
                auto method = render::parse_method(item);
                if (!method) throw CliError("--methods: '" + item + "' is not one of " + render::method_names());
                if (std::find(p.methods.begin(), p.methods.end(), *method) != p.methods.end())
                    throw CliError("--methods: '" + item + "' is given twice");
                p.methods.push_back(*method);
            }
        }
        if (auto v = flags.text("lights")) {
            if (p.own_lights) throw CliError("--lights: " + p.name + " keeps its own lights (their layout is its case)");
            p.lights = parse_list<int>("lights", *v, 0, 1000000);
        }
        if (auto v = flags.text("tessellation")) p.tessellation = parse_list<int>("tessellation", *v, 3, 4096);
        if (auto v = flags.text("cutoff")) p.cutoffs = parse_list<double>("cutoff", *v, 0.0, 1e30);
        if (auto v = flags.text("error")) p.tree_errors = parse_list<double>("error", *v, 0.0, 1.0);
        if (auto n = tree_min_lights(flags)) p.tree_min_lights = *n;
        if (auto size = flags.size("size", scene::max_image_edge)) std::tie(p.width, p.height) = *size;
        if (auto d = flags.number("density", 0.01, 1e6)) p.density = d;
    }
}

void write_results(const io::OutputDir& staging, const nlohmann::json& results) {
    io::write_json(staging.file("results.json"), results);
    write_text(staging.file("results.csv"), bench::results_csv(results["configurations"]));
}

// --merge DIR... [--out DIR] [--no-report]: the shards' rows and images into one output folder.
int merge(const std::vector<std::string>& args) {
    std::vector<std::string> dirs, rest;
    size_t k = 1;
    for (; k < args.size() && !args[k].starts_with("--"); ++k) dirs.push_back(args[k]);
    rest.assign(args.begin() + long(k), args.end());
    const Flags flags(rest, {"out"}, {"no-report"});
    const bench::MergedShards shards = bench::merge_shards(dirs);
    const nlohmann::json& merged = shards.results;
    // Every image of every row, checked before anything is written.
    std::map<std::string, std::filesystem::path> images;  // "images/NAME" -> the shard's file
    for (size_t r = 0; r < merged["configurations"].size(); ++r) {
        const nlohmann::json& row = merged["configurations"][r];
        const std::string& folder = shards.folders[r];
        for (const char* key : {"image", "error_map", "truth_image"}) {
            const std::string rel = row[key];
            images.emplace(rel,
                           bench::shard_image(folder, rel, folder + "/results.json", row["id"].get<std::string>(), key));
        }
    }
    const std::string out = flags.text("out").value_or("out/bench");
    io::OutputDir staging(out, output_names);
    std::filesystem::create_directories(staging.file("images"));
    for (const auto& [rel, from] : images) std::filesystem::copy_file(from, staging.file(rel));
    if (!merged["machine"]["differs"].is_null())
        std::fprintf(stderr, "shadelab bench: warning: %s\n", merged["machine"]["differs"].get<std::string>().c_str());
    write_results(staging, merged);
    staging.commit();
    std::fprintf(stderr, "shadelab bench: merged %zu shards, %zu configurations\n", dirs.size(),
                 merged["configurations"].size());
    run_report(flags, out, staging.target());
    return 0;
}

}  // namespace

int run_bench(const std::vector<std::string>& args) {
    if (std::find(args.begin(), args.end(), "--help") != args.end()) {
        std::fputs(bench_help().c_str(), stdout);
        return 0;
    }
    if (!args.empty() && args[0] == "--compare") {
        if (args.size() != 3) throw CliError("--compare takes two results.json files");
        return compare(args[1], args[2]);
    }
    if (!args.empty() && args[0] == "--merge") return merge(args);
    const Flags flags(args,
                      {"scene", "scenes", "methods", "lights", "tessellation", "cutoff", "error", "tree-min-lights",
                       "density", "size", "frames", "animate", "device", "max-memory", "out", "shard", "check-pixels"},
                      {"quick", "no-report", "validate", "roofline"});
    if (auto names = flags.text("scenes"); flags.has("animate") && names && *names == "area")
        throw CliError("--animate: not with --scenes area, whose lights stand still");
    if (auto names = flags.text("scenes");
        names && (*names == "area" || names->find("area,") != std::string::npos || names->ends_with(",area")))
        return *names == "area" ? area_study(flags)
                                : throw CliError("--scenes: 'area' is a study of its own; give it alone");
    if (auto names = flags.text("scenes");
        names && (*names == "scale" || names->find("scale,") != std::string::npos || names->ends_with(",scale")))
        return *names == "scale" ? scale_study(flags)
                                 : throw CliError("--scenes: 'scale' is a study of its own; give it alone");
    if (flags.has("check-pixels")) throw CliError("--check-pixels: only with --scenes scale");
    bench::SweepOptions o = bench::default_sweep(flags.has("quick"), SHADELAB_SOURCE_DIR "/assets");
    apply_scene_flags(flags, o);
    if (auto v = flags.text("shard")) std::tie(o.shard_index, o.shard_count) = parse_shard(*v);
    o.frames = int(flags.integer("frames", 1, 1000).value_or(o.frames));
    o.animate = int(flags.integer("animate", 1, 1000).value_or(0));
    if (o.animate > 0 && flags.has("frames"))
        throw CliError("--animate N times the N frames of the lights' motion; give it without --frames");
    const std::string out = flags.text("out").value_or("out/bench");
    // Each scene file read once here, for the budget and for the hashes of what the sweep reads.
    const scene::MemoryBudget budget = memory_budget(flags);
    std::vector<scene::Scene> loaded;
    for (bench::ScenePreset& p : o.scenes) {
        loaded.push_back(preset_scene(p, budget));
        bench::set_own_light_count(p, loaded.back());
    }
    check_sweep_budget(o, loaded, budget, flags.has("size"));
    const nlohmann::json sources = scene_sources(o, loaded);
    if (o.animate > 0)
        for (size_t k = 0; k < loaded.size(); ++k)
            if (!scene::has_moving_lights(loaded[k]))
                std::fprintf(stderr, "shadelab bench: warning: --animate: the lights of %s do not move\n",
                             o.scenes[k].name.c_str());

    if (flags.has("roofline")) {
        auto ctx = gpu::create_context({flags.text("device").value_or(""), flags.has("validate")});
        return roofline(*ctx, o, out);
    }
    // Results land in a staging folder that replaces `out` only when the sweep completed; claimed
    // before the sweep so that a bad --out fails at once, and never a folder holding other files.
    io::OutputDir staging(out, output_names);
    auto ctx = gpu::create_context({flags.text("device").value_or(""), flags.has("validate")});
    const std::vector<bench::Configuration> configs = bench::shard_configurations(o);
    std::fprintf(stderr, "shadelab bench: %zu configurations in %zu scenes%s on %s\n", configs.size(), o.scenes.size(),
                 o.shard_count > 1 ? (", shard " + *flags.text("shard")).c_str() : "", ctx->device_name().c_str());
    // The ceilings of the compute lighting, measured in the same run on the same device (at the
    // first scene with the compute lighting, at its size), so that each configuration's
    // evaluations per second can be read against them. Measured first: after a sweep, lavapipe's
    // timestamps around a lone compute dispatch came out near zero (the dispatch ran, its wall time
    // was right), which the passes of a frame never showed.
    std::optional<bench::Roofline> ceiling;
    const auto lit = std::find_if(o.scenes.begin(), o.scenes.end(), has_compute_lighting);
    if (lit != o.scenes.end()) {
        ceiling = bench::measure_roofline(*ctx, preset_scene(*lit), lit->width, lit->height, ceiling_lights, o.frames);
        print_roofline(stderr, *ctx, *ceiling);
    }
    ProgressBar bar(configs);
    nlohmann::json rows =
        bench::run_sweep(o, *ctx, staging.file(""),
                         [&](size_t k, size_t n, const bench::Configuration& c) { bar.update(k, n, bench::row_id(o, c)); });
    bar.finish();
    if (ceiling) bench::set_ceiling_fractions(rows, ceiling->phong_evaluations_per_s);
    if (ctx->validation->errors > 0)
        throw std::runtime_error(std::to_string(ctx->validation->errors.load()) +
                                 " Vulkan validation errors; nothing written");

    const nlohmann::json results = {{"shadelab_bench", 1},
                                    {"machine", machine_json(*ctx)},
                                    {"parameters", bench::sweep_parameters(o)},
                                    {"sources", sources},
                                    {"ceilings", ceiling ? roofline_json(*ceiling) : nlohmann::json(nullptr)},
                                    {"csv_columns", bench::csv_columns()},
                                    {"configurations", rows}};
    write_results(staging, results);
    staging.commit();
    run_report(flags, out, staging.target());
    return 0;
}

}  // namespace app
