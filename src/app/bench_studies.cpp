// The studies of `shadelab bench` that are not sweeps: --scenes area (how many point lights the
// area lights need) and --scenes scale (what the light count costs).
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "app/bench_common.h"
#include "bench/area_study.h"
#include "bench/scale_study.h"
#include "gpu/context.h"
#include "io/json_file.h"
#include "io/output_dir.h"
#include "render/method.h"
#include "scene/lights.h"
#include "scene/scene_budget.h"
#include "scene/scene_file.h"

namespace app {
namespace {

// The area study's scenes: ceiling panels and a disc over a glossy floor, and a glTF model whose
// emissive triangles are its lights.
const std::vector<std::string> area_study_scenes = {"assets/area_lights.json", "assets/emissive_panels.json"};

}  // namespace

// --scenes area: how many point lights the area lights of area_study_scenes need, for each method
// (bench/area_study.h), into DIR/area_lights.json and .csv, the images, and report.html.
int area_study(const Flags& flags) {
    for (const char* flag : {"scene", "tessellation", "density", "shard", "roofline", "check-pixels"})
        if (flags.has(flag)) throw CliError(std::string("--") + flag + ": not with --scenes area");
    bench::AreaStudyOptions o;
    if (flags.has("quick")) o.samples = {4, 16}, o.width = 64, o.height = 36, o.frames = 1;
    if (auto v = flags.text("lights")) o.samples = parse_list<int>("lights", *v, 1, 1000000);
    if (auto v = flags.text("cutoff")) o.cutoffs = parse_list<double>("cutoff", *v, 0.0, 1e30);
    if (auto v = flags.text("error")) o.tree_errors = parse_list<double>("error", *v, 0.0, 1.0);
    if (auto m = flags.text("methods")) {
        o.methods.clear();
        std::stringstream items(*m);
        for (std::string item; std::getline(items, item, ',');) {
            auto method = render::parse_method(item);
            if (!method || *method == render::Method::reference)
                throw CliError("--methods: '" + item + "' is not one of the methods but reference (" +
                               render::method_names(",") + ")");
            o.methods.push_back(*method);
        }
    }
    if (auto size = flags.size("size", scene::max_image_edge)) std::tie(o.width, o.height) = *size;
    o.frames = int(flags.integer("frames", 1, 1000).value_or(o.frames));
    const scene::MemoryBudget budget = memory_budget(flags);
    const int largest = *std::max_element(o.samples.begin(), o.samples.end());
    std::vector<scene::Scene> scenes;
    for (const std::string& name : area_study_scenes) {
        scene::Scene s = scene::load_scene_file(SHADELAB_SOURCE_DIR "/" + name, budget);
        s.source = name;
        if (auto n = tree_min_lights(flags)) s.tree_min_lights = *n;
        if (uint64_t(largest) * s.area_lights.size() > scene::max_generated_lights)
            throw CliError("--lights: " + std::to_string(largest) + " samples for each of " + name + "'s " +
                           std::to_string(s.area_lights.size()) + " area lights are more than the " +
                           std::to_string(scene::max_generated_lights) + " generated lights a scene may have");
        scene::Scene biggest = s;
        biggest.width = o.width, biggest.height = o.height;
        for (scene::AreaLight& a : biggest.area_lights) a.samples = largest;
        scene::check_scene_budget(biggest, budget, true, flags.has("size") ? "--size" : "the study's size");
        scenes.push_back(std::move(s));
    }
    const std::string out = flags.text("out").value_or("out/bench");
    io::OutputDir staging(out, output_names);
    auto ctx = gpu::create_context({flags.text("device").value_or(""), flags.has("validate")});
    std::fprintf(stderr, "shadelab bench: area lights, %zu scenes, %zu sample counts, %dx%d, on %s\n", scenes.size(),
                 o.samples.size(), o.width, o.height, ctx->device_name().c_str());
    const nlohmann::json study =
        bench::run_area_study(*ctx, scenes, o, staging.file(""), [](size_t k, size_t n, const std::string& id) {
            std::fprintf(stderr, "shadelab bench: [%zu/%zu] %s\n", k + 1, n, id.c_str());
        });
    if (ctx->validation->errors > 0)
        throw std::runtime_error(std::to_string(ctx->validation->errors.load()) +
                                 " Vulkan validation errors; nothing written");
    nlohmann::json j = {{"shadelab_area_study", 2},
                        {"machine", machine_json(*ctx)},
                        {"width", o.width},
                        {"height", o.height},
                        {"frames", o.frames}};
    j.update(study);
    io::write_json(staging.file("area_lights.json"), j);
    write_text(staging.file("area_lights.csv"), bench::area_study_csv(study["rows"]));
    staging.commit();
    for (const nlohmann::json& s : study["scenes"])
        for (const auto& [setting, n] : s["first_samples_within_1pct_rmse"].items())
            std::fprintf(stderr, "shadelab bench: %s, %s: %s\n", s["scene"].get<std::string>().c_str(), setting.c_str(),
                         n.is_null() ? "never within 1% RMSE of the exact image here"
                                     : ("within 1% RMSE from " + n.dump() + " samples per area light").c_str());
    run_report(flags, out, staging.target(), "area_report.py", "area_lights.json, area_lights.csv and images/");
    return 0;
}

// --scenes scale: what a frame of assets/many_lights.json at full reach costs as its light count
// grows (bench/scale_study.h), into DIR/scale.json and .csv, and report.html.
int scale_study(const Flags& flags) {
    // The study measures the cut itself at every count (ScaleStudyOptions): no --tree-min-lights.
    for (const char* flag :
         {"scene", "tessellation", "density", "shard", "roofline", "methods", "cutoff", "tree-min-lights"})
        if (flags.has(flag)) throw CliError(std::string("--") + flag + ": not with --scenes scale");
    bench::ScaleStudyOptions o;
    if (flags.has("quick")) o.lights = {256, 2048}, o.naive_up_to = 2048, o.width = 64, o.height = 36, o.frames = 1;
    if (auto v = flags.text("lights")) o.lights = parse_list<int>("lights", *v, 1, int(scene::max_generated_lights));
    if (auto e = flags.text("error")) {
        const std::vector<double> errors = parse_list<double>("error", *e, 0.0, 1.0);
        if (errors.size() != 1) throw CliError("--error: one E with --scenes scale");
        o.tree_error = errors[0];
    }
    if (auto size = flags.size("size", scene::max_image_edge)) std::tie(o.width, o.height) = *size;
    o.frames = int(flags.integer("frames", 1, 1000).value_or(o.frames));
    o.animate = int(flags.integer("animate", 1, 1000).value_or(0));
    if (o.animate > 0 && flags.has("frames"))
        throw CliError("--animate N times the N frames of the lights' motion; give it without --frames");
    o.check_pixels = int(flags.integer("check-pixels", 1, 1 << 20).value_or(o.check_pixels));
    const scene::MemoryBudget budget = memory_budget(flags);
    const std::string name = "assets/many_lights.json";
    scene::Scene base = scene::load_scene_file(SHADELAB_SOURCE_DIR "/" + name, budget);
    base.source = name;
    scene::Scene biggest = base;
    biggest.width = o.width, biggest.height = o.height;
    biggest.attenuation.cutoff = 0.0;
    scene::replace_lights(biggest, *std::max_element(o.lights.begin(), o.lights.end()));
    scene::check_scene_budget(biggest, budget, true, flags.has("size") ? "--size" : "the study's size");
    const std::string out = flags.text("out").value_or("out/bench");
    io::OutputDir staging(out, output_names);
    auto ctx = gpu::create_context({flags.text("device").value_or(""), flags.has("validate")});
    std::fprintf(stderr, "shadelab bench: the light count's cost, %zu counts, %dx%d, E %g, on %s\n", o.lights.size(),
                 o.width, o.height, o.tree_error, ctx->device_name().c_str());
    const nlohmann::json study = bench::run_scale_study(*ctx, base, o, [](size_t k, size_t n, const std::string& id) {
        std::fprintf(stderr, "shadelab bench: [%zu/%zu] %s\n", k + 1, n, id.c_str());
    });
    if (ctx->validation->errors > 0)
        throw std::runtime_error(std::to_string(ctx->validation->errors.load()) +
                                 " Vulkan validation errors; nothing written");
    nlohmann::json j = {{"shadelab_scale_study", 1},
                        {"machine", machine_json(*ctx)},
                        {"scene", name},
                        {"width", o.width},
                        {"height", o.height},
                        {"frames", o.animate > 0 ? o.animate : o.frames},
                        {"animate", o.animate > 0 ? nlohmann::json(o.animate) : nlohmann::json(nullptr)},
                        {"check_pixels", o.check_pixels}};
    j.update(study);
    io::write_json(staging.file("scale.json"), j);
    write_text(staging.file("scale.csv"), bench::scale_study_csv(study["rows"]));
    staging.commit();
    for (const auto& [method, passes] : study["slopes"].items()) {
        std::string line;
        for (const auto& [pass, slope] : passes.items()) {
            char value[32] = "n/a";
            if (!slope.is_null()) std::snprintf(value, sizeof value, "%.3f", slope.get<double>());
            line += (line.empty() ? "" : ", ") + pass + " " + value;
        }
        std::fprintf(stderr, "shadelab bench: %s, log-log slope of time against the light count: %s\n", method.c_str(),
                     line.c_str());
    }
    run_report(flags, out, staging.target(), "scale_report.py", "scale.json and scale.csv");
    return 0;
}

}  // namespace app
