#include "bench/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include "bench/metrics.h"
#include "bench/result_columns.h"
#include "gpu/context.h"
#include "io/image_files.h"
#include "model/raycast.h"
#include "render/reference_shading.h"
#include "scene/area_lights.h"
#include "scene/default_scene.h"
#include "scene/lights.h"
#include "scene/prepared_scene.h"
#include "scene/scene_file.h"
#include "shared.h"

namespace bench {
namespace {

std::string number_text(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

nlohmann::json pass_json(const render::Frame& frame, const std::string& name) {
    for (const render::PassTime& p : frame.passes)
        if (p.name == name) return {{"median", p.median_ms}, {"min", p.min_ms}, {"max", p.max_ms}};
    return nullptr;
}

// Light–pixel evaluations per second of the compute lighting pass (median time); null without one.
nlohmann::json evaluations_per_s(const render::Frame& frame) {
    for (const render::PassTime& p : frame.passes)
        if (p.name == "lighting" && p.median_ms > 0.0 && frame.stats.evaluated > 0)
            return double(frame.stats.evaluated) / (p.median_ms * 1e-3);
    return nullptr;
}

// Moves everything by `d`: objects, explicit and area lights and the camera (generated lights follow the
// objects' bounds in replace_lights).
void translate(scene::Scene& s, glm::dvec3 d) {
    for (scene::Object& o : s.objects) {
        if (o.matrix)
            (*o.matrix)[3] += glm::dvec4(d, 0.0);
        else
            o.translation += d;
    }
    for (scene::PointLight& l : s.point_lights) l.position += d;
    for (scene::AreaLight& a : s.area_lights) a.center += d;
    s.camera.position += d;
    s.camera.target += d;
}

// The scene of one configuration: its lights (of the preset's reach, or its area lights' samples),
// tessellation, cutoff and placement.
scene::Scene configured_scene(const scene::Scene& base, const Configuration& c, const ScenePreset& preset) {
    scene::Scene s = base;
    translate(s, glm::dvec3(c.offset, 0.0, c.offset));
    if (preset.area_samples)
        for (scene::AreaLight& a : s.area_lights) a.samples = c.lights;
    else
        scene::replace_lights(s, c.lights);
    if (const std::optional<double> light_range = preset.light_range) {
        // A range is part of the light (the window of docs/model.md): the truth has it too.
        const size_t explicit_lights = s.point_lights.size();
        scene::expand_light_generators(s);
        for (size_t k = explicit_lights; k < s.point_lights.size(); ++k) s.point_lights[k].range = *light_range;
    }
    for (scene::Object& o : s.objects) o.tessellation = c.tessellation;
    s.attenuation.cutoff = c.cutoff;
    s.tree_error = c.tree_error;
    return s;
}

// The camera turned by `degrees` about the vertical through its target: a step of the camera path
// along which the bench measures flicker.
void orbit(scene::Scene& s, double degrees) {
    const glm::dvec3 d = s.camera.position - s.camera.target;
    const double a = glm::radians(degrees), c = std::cos(a), sn = std::sin(a);
    s.camera.position = s.camera.target + glm::dvec3(c * d.x + sn * d.z, d.y, -sn * d.x + c * d.z);
}

// The camera path of the flicker measure: frames at most 160x90 (cheap beside the row itself),
// each turned by a further half degree (about 1 pixel a frame at the floor's centre here).
constexpr int flicker_frames = 8;
constexpr double flicker_step_degrees = 0.5;

// A frame's RGBA as one value per pixel, as the truth images are.
std::vector<glm::dvec4> as_pixels(const std::vector<float>& rgba) {
    std::vector<glm::dvec4> out(rgba.size() / 4);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = glm::dvec4(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]);
    return out;
}

// max |frame - exact| / exact over covered pixels and channels, where exact is above 1e-6 of
// its peak (below, the ratio measures the float rounding of a near-zero value, not the method).
double max_relative_error(const std::vector<float>& rgba, const std::vector<glm::dvec4>& exact) {
    double peak = 0, worst = 0;
    for (const glm::dvec4& e : exact) peak = std::max({peak, e.r, e.g, e.b});
    for (size_t i = 0; i < exact.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (exact[i].a > 0 && exact[i][c] > 1e-6 * peak)
                worst = std::max(worst, std::abs(double(rgba[4 * i + c]) - exact[i][c]) / exact[i][c]);
    return worst;
}

// Max error of the GPU lighting against the CPU model on the frame's own G-buffer, relative to the
// peak, on at most `samples` evenly strided pixels (the model over every light is costly). `s`: the
// scene the frame rendered, prepared (the lights and ranges the renderer used).
double gbuffer_error(const render::Frame& frame, const scene::Scene& s, size_t samples) {
    const size_t pixels = frame.gbuffer.position.size();
    const size_t stride = std::max<size_t>(1, pixels / samples);
    render::GBufferContents sub{int((pixels + stride - 1) / stride), 1, frame.gbuffer.origin, {}, {}, {}, {}};
    for (size_t i = 0; i < pixels; i += stride) {
        sub.position.push_back(frame.gbuffer.position[i]);
        sub.normal.push_back(frame.gbuffer.normal[i]);
        sub.albedo.push_back(frame.gbuffer.albedo[i]);
        sub.specular.push_back(frame.gbuffer.specular[i]);
    }
    sub.width = int(sub.position.size());
    const std::vector<glm::dvec4> reference = render::shade_reference(sub, s);
    double peak = 0, err = 0;
    for (size_t k = 0; k < reference.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            peak = std::max(peak, reference[k][c]);
            const double v = frame.color[4 * (k * stride) + c];
            err = std::max(err, std::isfinite(v) ? std::abs(v - reference[k][c]) : INFINITY);
        }
    }
    return peak > 0 ? err / peak : err;
}

// Mean number of lights whose cutoff range covers each of `points`.
double mean_lights_in_range(const scene::Scene& s, const std::vector<glm::dvec3>& points, double cutoff) {
    scene::Scene c = s;
    c.attenuation.cutoff = cutoff;
    scene::assign_light_ranges(c);
    double count = 0;
    for (const glm::dvec3& p : points)
        for (const scene::PointLight& l : c.point_lights)
            count += (!l.range || glm::length(l.position - p) < *l.range) ? 1.0 : 0.0;
    return count / double(std::max<size_t>(points.size(), 1));
}

// The cutoff at which a surface point is reached by `density` lights on average: bisection in
// log(cutoff) (the count falls as the cutoff rises), on points ray-cast at 64 x 36.
double cutoff_for_density(const scene::Scene& lit, double density) {
    scene::Scene probe = lit;
    probe.width = 64;
    probe.height = 36;
    std::vector<glm::dvec3> points;
    for (const model::RayHit& h : model::raycast_scene(probe))
        if (h.hit) points.push_back(h.surface.position);
    double lo = 1e-8, hi = 1e4;  // counts: all lights at lo, none at hi
    for (int k = 0; k < 40; ++k) {
        const double mid = std::sqrt(lo * hi);
        (mean_lights_in_range(lit, points, mid) > density ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
}

using render::Method;

ScenePreset default_scene_preset(bool quick) {
    ScenePreset p;
    p.name = "default";
    p.scene_label = "<default scene>";
    p.methods = {Method::flat,           Method::gouraud,  Method::forward_phong,
                 Method::deferred_naive, Method::deferred, Method::deferred_tree};
    p.precision_study = true;
    if (quick) {
        p.lights = {16, 64};
        p.tessellation = {6, 24};
        p.cutoffs = {0.0, 0.01};
        p.width = 96, p.height = 54;
    } else {
        // At 320x180 a sphere spans 40 pixels: per-vertex shading loses little here.
        p.lights = {16, 256, 1024};
        p.tessellation = {8, 16, 32};
        p.cutoffs = {0.0, 0.001, 0.01};
    }
    return p;
}

// Short ranges over a wide floor: the regime where tiled culling and the light tree pay.
ScenePreset many_lights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "many_lights";
    p.scene_file = assets + "/many_lights.json";
    p.scene_label = "assets/many_lights.json";
    p.methods = {Method::gouraud, Method::deferred_naive, Method::deferred, Method::deferred_tree};
    // Lights of a short reach: each tile lists tens of the thousands. Without one, the
    // inverse-square tails of thousands of lights add up to most of the light, and no cutoff short
    // enough to pay comes near the exact image (measured: FLIP 0.29 at cutoff 0.003).
    p.light_range = 6.0;
    p.cutoffs = {0.0};  // a light's own range wins over the cutoff's
    if (quick) {
        p.lights = {64};
        p.tessellation = {6};
        p.tree_errors = {0.05};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {1024, 4096};
        p.tessellation = {16};
        p.tree_errors = {0.01, 0.05, 0.2};
        p.width = 480, p.height = 270;
    }
    return p;
}

// The same floor and lights at full reach, no range and no cutoff: what the light tree is for,
// where every light contributes everywhere and deferred's culling has nothing to cull. The tree at
// several E, each against the exact image (deferred-naive) for its measured error and its proven
// bound.
ScenePreset many_lights_full_reach_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "many_lights_full_reach";
    p.scene_file = assets + "/many_lights.json";
    p.scene_label = "assets/many_lights.json";
    p.methods = {Method::deferred_naive, Method::deferred_tree};
    p.cutoffs = {0.0};
    if (quick) {
        p.lights = {64};
        p.tessellation = {6};
        p.tree_errors = {0.05, 1.0};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {4096};
        p.tessellation = {16};
        p.tree_errors = {0.05, 0.3, 1.0};
        p.width = 480, p.height = 270;
    }
    return p;
}

// The area-light study's room (assets/area_lights.json): two ceiling panels and a disc as oriented
// point lights, `lights` samples each, against the CPU model of the same samples. How many samples
// the area lights need, against their integrals, is `bench --scenes area`'s question.
ScenePreset area_lights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "area_lights";
    p.scene_file = assets + "/area_lights.json";
    p.scene_label = "assets/area_lights.json";
    p.methods = {Method::gouraud, Method::deferred_naive, Method::deferred, Method::deferred_tree};
    p.area_samples = true;
    p.cutoffs = {0.0};
    p.tree_errors = {0.05};
    if (quick) {
        p.lights = {4};
        p.tessellation = {8};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {64, 1024};
        p.tessellation = {16};
    }
    return p;
}

// Highlights of m = 200 to 800 on large spheres, whose triangles span many pixels: where Gouraud
// misses what no vertex samples.
ScenePreset narrow_highlights_preset(bool quick, const std::string& assets) {
    ScenePreset p;
    p.name = "narrow_highlights";
    p.scene_file = assets + "/narrow_highlights.json";
    p.scene_label = "assets/narrow_highlights.json";
    p.methods = {Method::gouraud, Method::forward_phong, Method::deferred};
    p.cutoffs = {0.0};
    if (quick) {
        p.lights = {4};
        p.tessellation = {8};
        p.width = 96, p.height = 54;
    } else {
        p.lights = {16, 64};
        p.tessellation = {8, 16, 32, 64};
        p.width = 480, p.height = 270;
    }
    return p;
}

}  // namespace

SweepOptions default_sweep(bool quick, const std::string& assets_dir) {
    SweepOptions o;
    o.quick = quick;
    o.frames = quick ? 1 : 3;
    o.scenes = {default_scene_preset(quick), many_lights_preset(quick, assets_dir),
                many_lights_full_reach_preset(quick, assets_dir), narrow_highlights_preset(quick, assets_dir),
                area_lights_preset(quick, assets_dir)};
    return o;
}

std::string Configuration::id() const {
    std::string id = render::method_name(method) + "-l" + std::to_string(lights) + "-t" + std::to_string(tessellation) +
                     "-c" + number_text(cutoff);
    if (method == render::Method::deferred_tree) id += "-e" + number_text(tree_error);
    if (gbuffer_fp16 || offset != 0.0) id += std::string(gbuffer_fp16 ? "-fp16" : "-fp32") + "-o" + number_text(offset);
    return id;
}

std::string row_id(const SweepOptions& o, const Configuration& c) { return o.scenes[c.scene].name + "/" + c.id(); }

std::vector<Configuration> configurations(const SweepOptions& o) {
    std::vector<Configuration> out;
    for (size_t k = 0; k < o.scenes.size(); ++k) {
        const ScenePreset& p = o.scenes[k];
        const size_t first = out.size();
        for (int lights : p.lights)  // light count outermost: one ground truth per count
            for (int t : p.tessellation)
                for (render::Method m : p.methods) {
                    if (p.density) {
                        out.push_back({m, lights, t, -1.0, false, 0.0,
                                       p.tree_errors.front()});  // cutoff chosen per light count in run_sweep
                    } else if (m == render::Method::deferred) {
                        for (double c : p.cutoffs) out.push_back({m, lights, t, c});
                    } else if (m == render::Method::deferred_tree) {
                        // Every light at full reach: the tree's far field stands in for the cutoff.
                        for (double e : p.tree_errors) out.push_back({m, lights, t, 0.0, false, 0.0, e});
                    } else {
                        out.push_back({m, lights, t, 0.0});
                    }
                }
        const bool tiled = std::find(p.methods.begin(), p.methods.end(), render::Method::deferred) != p.methods.end();
        if (p.precision_study && tiled && !p.density) {
            const int lights = p.lights[std::min<size_t>(1, p.lights.size() - 1)];
            const int t = p.tessellation[p.tessellation.size() / 2];
            for (double offset : o.precision_offsets)
                for (bool fp16 : {false, true})
                    if (fp16 || offset != 0.0)  // fp32 at the origin is in the main sweep already
                        out.push_back({render::Method::deferred, lights, t, 0.0, fp16, offset});
        }
        for (size_t i = first; i < out.size(); ++i) out[i].scene = k;
    }
    for (size_t i = 0; i < out.size(); ++i) out[i].index = i;
    return out;
}

std::vector<Configuration> shard_configurations(const SweepOptions& o) {
    std::vector<Configuration> out;
    for (const Configuration& c : configurations(o))
        if (c.index % size_t(o.shard_count) == size_t(o.shard_index - 1)) out.push_back(c);
    return out;
}

nlohmann::json sweep_parameters(const SweepOptions& o) {
    nlohmann::json scenes = nlohmann::json::array(), methods = nlohmann::json::array();
    for (const ScenePreset& p : o.scenes) {
        nlohmann::json m = nlohmann::json::array();
        for (render::Method x : p.methods) {
            m.push_back(render::method_name(x));
            if (std::find(methods.begin(), methods.end(), render::method_name(x)) == methods.end())
                methods.push_back(render::method_name(x));
        }
        scenes.push_back({{"name", p.name},
                          {"scene", p.scene_label},
                          {"width", p.width},
                          {"height", p.height},
                          {"methods", m},
                          {"lights", p.lights},
                          {"tessellation", p.tessellation},
                          {"cutoff", p.cutoffs},
                          {"tree_error", p.tree_errors},
                          {"density", p.density ? nlohmann::json(*p.density) : nlohmann::json(nullptr)},
                          {"light_range", p.light_range ? nlohmann::json(*p.light_range) : nlohmann::json(nullptr)},
                          {"lights_are_area_samples", p.area_samples},
                          {"precision_study", p.precision_study}});
    }
    return {{"scenes", scenes},
            {"methods", methods},
            {"frames", o.frames},
            {"precision_offsets", o.precision_offsets},
            {"quick", o.quick},
            {"exposure", o.exposure > 0 ? nlohmann::json(o.exposure) : nlohmann::json("auto")},
            {"error_target_flip", o.error_target_flip},
            {"sweep_size", configurations(o).size()},
            {"shard", o.shard_count > 1 ? nlohmann::json({{"index", o.shard_index}, {"count", o.shard_count}})
                                        : nlohmann::json(nullptr)}};
}

nlohmann::json run_sweep(const SweepOptions& o, const gpu::Context& ctx, const std::string& out_dir,
                         const Progress& progress) {
    // Each scene once, at its preset's size.
    std::vector<scene::Scene> bases;
    for (const ScenePreset& p : o.scenes) {
        scene::Scene base = p.scene_file ? scene::load_scene_file(*p.scene_file) : scene::default_scene();
        if (p.density && std::any_of(base.objects.begin(), base.objects.end(),
                                     [](const scene::Object& ob) { return ob.kind == scene::MeshKind::triangles; }))
            throw std::invalid_argument("--density calibrates on the exact surfaces of procedural objects; " + base.source +
                                        " has triangle meshes: give --cutoff instead");
        base.width = p.width;
        base.height = p.height;
        bases.push_back(std::move(base));
    }
    const std::filesystem::path images = std::filesystem::path(out_dir) / "images";
    std::filesystem::create_directories(images);

    render::Renderer renderer(ctx);
    const std::vector<Configuration> configs = shard_configurations(o);
    nlohmann::json rows = nlohmann::json::array();
    // By scene, light count, offset (tessellation, for meshes).
    std::map<std::tuple<size_t, int, double, int>, std::vector<glm::dvec4>> truths;
    std::map<std::tuple<size_t, int, double, int>, double> exposures;  // of the PNGs, PSNR and FLIP
    std::map<std::pair<size_t, int>, double> density_cutoffs;          // by scene and light count
    // deferred-naive at cutoff 0 (every light at full reach) by scene, light count, tessellation and
    // offset: the exact lighting on the same G-buffer, which the cutoff and the light tree approximate.
    std::map<std::tuple<size_t, int, int, double>, std::vector<glm::dvec4>> exact_lighting;
    // deferred-naive along the flicker measure's camera path, by scene, light count, tessellation
    // and step.
    std::map<std::tuple<size_t, int, int, int>, std::vector<float>> path_exact;
    for (size_t k = 0; k < configs.size(); ++k) {
        Configuration c = configs[k];
        const ScenePreset& preset = o.scenes[c.scene];
        const scene::Scene& sized = bases[c.scene];
        const std::string prefix = preset.name + "-";  // of its images: images/ holds files only
        if (preset.density) {
            if (!density_cutoffs.count({c.scene, c.lights})) {
                scene::Scene lit = configured_scene(sized, {c.method, c.lights, c.tessellation, 0.0}, preset);
                scene::expand_light_generators(lit);
                scene::expand_area_lights(lit);
                density_cutoffs[{c.scene, c.lights}] = cutoff_for_density(lit, *preset.density);
            }
            c.cutoff = density_cutoffs[{c.scene, c.lights}];
        }
        progress(k, configs.size(), c);
        scene::Scene configured = configured_scene(sized, c, preset);

        const bool meshes = std::any_of(configured.objects.begin(), configured.objects.end(),
                                        [](const scene::Object& ob) { return ob.kind == scene::MeshKind::triangles; });
        // With meshes the truth comes from a G-buffer, whose procedural objects follow the
        // tessellation: one truth per tessellation then.
        const auto truth_key = std::tuple(c.scene, c.lights, c.offset, meshes ? c.tessellation : 0);
        const std::string truth_image = "images/" + prefix + "truth-l" + std::to_string(c.lights) +
                                        (c.offset != 0.0 ? "-o" + number_text(c.offset) : "") +
                                        (meshes ? "-t" + std::to_string(c.tessellation) : "") + ".png";
        if (!truths.count(truth_key)) {
            // Exact geometry, every light, no cutoff: what every method approximates. Triangle meshes
            // (glTF) have no exact surface beyond their triangles: there the truth is the model on
            // the G-buffer, which leaves the lighting's own error. Area lights count as their samples
            // here (bench --scenes area judges the samples against the integrals).
            scene::Scene exact = configured;  // its lights' ranges not yet assigned
            exact.attenuation.cutoff = 0.0;
            scene::expand_light_generators(exact);
            scene::expand_area_lights(exact);
            truths[truth_key] = meshes
                                    ? render::shade_reference(
                                          renderer.render(scene::prepare(exact), {render::Method::deferred}).gbuffer, exact)
                                    : model::shade_exact(exact, model::raycast_scene(exact));
            exposures[truth_key] = o.exposure > 0.0 ? o.exposure : truth_exposure(truths[truth_key]);
            io::write_png_rgb8(out_dir + "/" + truth_image, preset.width, preset.height,
                               tone_mapped(truths[truth_key], exposures[truth_key]));
        }
        const std::vector<glm::dvec4>& truth = truths[truth_key];
        const double exposure = exposures[truth_key];
        // Moved, not copied: the lights are held once here and once by the renderer, as before.
        const scene::PreparedScene prepared = scene::prepare(std::move(configured));

        const auto start = std::chrono::steady_clock::now();
        const render::Frame frame = renderer.render(prepared, {c.method, o.frames, true, 1, c.gbuffer_fp16});
        const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

        const ImageError e = compare_images(frame.color, truth, exposure);
        const auto exact_key = std::tuple(c.scene, c.lights, c.tessellation, c.offset);
        const bool naive_c0 = c.method == render::Method::deferred_naive && c.cutoff == 0.0 && !c.gbuffer_fp16;
        if (naive_c0) exact_lighting[exact_key] = as_pixels(frame.color);
        // Compared with the exact lighting where the sweep has it, so a shard computes it where
        // another shard renders it: the rows do not depend on how the sweep was split.
        const bool naive_in_sweep = std::find(preset.methods.begin(), preset.methods.end(),
                                              render::Method::deferred_naive) != preset.methods.end() &&
                                    !preset.density;
        const bool against_exact = naive_in_sweep && render::method_passes(c.method).lighting &&
                                   c.method != render::Method::deferred_naive && !c.gbuffer_fp16 && c.offset == 0.0;
        if (against_exact && !exact_lighting.count(exact_key)) {
            Configuration naive = c;
            naive.method = render::Method::deferred_naive;
            naive.cutoff = 0.0;
            naive.tree_error = 0.0;
            exact_lighting[exact_key] = as_pixels(
                renderer.render(scene::prepare(configured_scene(sized, naive, preset)), {naive.method, 1, true, 0, false})
                    .color);
        }
        const auto exact = exact_lighting.find(exact_key);
        const ImageError lighting_error =
            against_exact ? compare_images(frame.color, exact->second, exposure) : ImageError{};
        // Seams: the steps at the tiles' borders beyond the exact image's, in the PNGs' tone map.
        const TileSeams seams =
            against_exact ? tile_seams(frame.color, exact->second, preset.width, preset.height, TILE_SIZE, exposure)
                          : TileSeams{};
        // Flicker: along a short camera path, the pixels whose exact image is stable but whose frame
        // changes by more than 1/255 beyond it (tone-mapped as the PNGs), summed over the frame pairs.
        std::optional<Flicker> path_flicker;
        if (against_exact && c.method == render::Method::deferred_tree) {
            path_flicker = Flicker{};
            std::vector<float> previous, previous_exact;
            for (int f = 0; f < flicker_frames; ++f) {
                Configuration naive = c;
                naive.method = render::Method::deferred_naive;
                naive.cutoff = 0.0, naive.tree_error = 0.0;
                const auto key = std::tuple(c.scene, c.lights, c.tessellation, f);
                auto at_step = [&](const Configuration& which) {
                    scene::Scene s = configured_scene(sized, which, preset);
                    s.width = std::min(s.width, 160), s.height = std::min(s.height, 90);
                    orbit(s, f * flicker_step_degrees);
                    return renderer.render(scene::prepare(std::move(s)), {which.method, 1, true, 0, false}).color;
                };
                if (!path_exact.count(key)) path_exact[key] = at_step(naive);
                std::vector<float> current = at_step(c);
                const std::vector<float>& current_exact = path_exact[key];
                if (f > 0) {
                    const Flicker step =
                        flicker(previous, as_pixels(previous_exact), current, as_pixels(current_exact), exposure);
                    path_flicker->stable += step.stable;
                    path_flicker->flickering += step.flickering;
                    path_flicker->max_excess_255 = std::max(path_flicker->max_excess_255, step.max_excess_255);
                }
                previous = std::move(current);
                previous_exact = current_exact;
            }
        }
        const std::string image = "images/" + prefix + c.id() + ".png",
                          error_map = "images/" + prefix + c.id() + "_error.png";
        io::write_png_preview(out_dir + "/" + image, preset.width, preset.height, frame.color, exposure);
        io::write_png_rgb8(out_dir + "/" + error_map, preset.width, preset.height,
                           error_heat_map(frame.color, truth, e.peak));

        const render::LightingStats& st = frame.stats;
        const bool gpu_lighting = render::method_passes(c.method).lighting;
        nlohmann::json row = {
            {"id", row_id(o, c)},
            {"index", c.index},
            {"scene", preset.name},
            {"method", render::method_name(c.method)},
            {"lights", c.lights},
            {"tessellation", c.tessellation},
            {"cutoff", c.cutoff},
            {"tree_error",
             c.method == render::Method::deferred_tree ? nlohmann::json(c.tree_error) : nlohmann::json(nullptr)},
            {"gbuffer_precision", render::is_deferred(c.method) ? nlohmann::json(frame.gbuffer_fp16 ? "fp16" : "fp32")
                                                                : nlohmann::json(nullptr)},
            {"offset", c.offset},
            {"gbuffer_bytes_per_pixel", frame.gbuffer_bytes_per_pixel},
            {"width", preset.width},
            {"height", preset.height},
            {"gbuffer_ms", pass_json(frame, "gbuffer")},
            {"culling_ms", pass_json(frame, "culling")},
            {"light_cut_ms", pass_json(frame, "light_cut")},
            {"light_tree_build_ms", c.method == render::Method::deferred_tree ? nlohmann::json(frame.light_tree_build_ms)
                                                                              : nlohmann::json(nullptr)},
            {"lighting_ms", pass_json(frame, "lighting")},
            {"forward_ms", pass_json(frame, "forward")},
            {"total_ms", {{"median", frame.total.median_ms}, {"min", frame.total.min_ms}, {"max", frame.total.max_ms}}},
            {"wall_ms", wall_ms},
            {"exposure", exposure},
            {"rmse", e.rmse},
            {"rmse_vs_exact", against_exact ? nlohmann::json(lighting_error.rmse) : nlohmann::json(nullptr)},
            {"max_vs_exact", against_exact ? nlohmann::json(lighting_error.max_abs) : nlohmann::json(nullptr)},
            {"max_relative_vs_exact",
             against_exact ? nlohmann::json(max_relative_error(frame.color, exact->second)) : nlohmann::json(nullptr)},
            {"tile_seams", against_exact ? nlohmann::json(seams.above) : nlohmann::json(nullptr)},
            {"tile_seam_max", against_exact ? nlohmann::json(seams.max_excess_255) : nlohmann::json(nullptr)},
            {"flicker_pixels", path_flicker ? nlohmann::json(path_flicker->flickering) : nlohmann::json(nullptr)},
            {"flicker_stable_pixels", path_flicker ? nlohmann::json(path_flicker->stable) : nlohmann::json(nullptr)},
            {"flicker_max", path_flicker ? nlohmann::json(path_flicker->max_excess_255) : nlohmann::json(nullptr)},
            // deferred-tree's proven bound of the same quantity, per pixel (its greatest and mean).
            {"error_bound_max", frame.error_bound.empty() ? nlohmann::json(nullptr) : nlohmann::json(st.error_bound_max)},
            {"error_bound_mean", frame.error_bound.empty() ? nlohmann::json(nullptr) : nlohmann::json(st.error_bound_mean)},
            {"max_abs_error", e.max_abs},
            {"psnr_db", std::isfinite(e.psnr_db) ? nlohmann::json(e.psnr_db) : nlohmann::json(nullptr)},
            {"non_finite", e.non_finite},
            {"gbuffer_max_error",
             gpu_lighting ? nlohmann::json(gbuffer_error(frame, prepared.scene(), 4096)) : nlohmann::json(nullptr)},
            {"evaluations", st.evaluated},
            {"in_range", st.in_range},
            {"culling_efficiency",
             st.evaluated ? nlohmann::json(double(st.in_range) / double(st.evaluated)) : nlohmann::json(nullptr)},
            {"evaluations_per_s", evaluations_per_s(frame)},
            {"ceiling_fraction", nullptr},  // set_ceiling_fractions, once the ceiling is measured
            {"mean_lights_per_tile", st.mean_lights_per_tile},
            {"coarse_list_tiles", st.coarse_list_tiles},
            {"overflow_tiles", st.overflow_tiles},
            {"own_cut_tiles", st.own_cut_tiles},
            {"all_lights_pixels", st.all_lights_pixels},
            {"lights_below_cutoff", frame.lights_below_cutoff},
            {"image", image},
            {"error_map", error_map},
            {"truth_image", truth_image},
            {"flip_mean", nullptr},
            {"flip_p99", nullptr}};
        check_row(row);
        rows.push_back(row);
    }
    return rows;
}

void set_ceiling_fractions(nlohmann::json& configurations, double ceiling_evaluations_per_s) {
    for (nlohmann::json& row : configurations)
        if (row["evaluations_per_s"].is_number() && ceiling_evaluations_per_s > 0.0)
            row["ceiling_fraction"] = row["evaluations_per_s"].get<double>() / ceiling_evaluations_per_s;
}

}  // namespace bench
