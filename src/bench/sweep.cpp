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

// Light–pixel evaluations per second of the compute lighting pass (median time); none without one.
std::optional<double> evaluations_per_s(const render::Frame& frame) {
    for (const render::PassTime& p : frame.passes)
        if (p.name == "lighting" && p.median_ms > 0.0 && frame.stats.evaluated > 0)
            return double(frame.stats.evaluated) / (p.median_ms * 1e-3);
    return std::nullopt;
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
    else if (!preset.own_lights)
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

// Whether the scene has glTF triangle meshes, which have no exact surface beyond their triangles.
bool has_triangle_meshes(const scene::Scene& s) {
    return std::any_of(s.objects.begin(), s.objects.end(),
                       [](const scene::Object& ob) { return ob.kind == scene::MeshKind::triangles; });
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

}  // namespace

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
        scenes.push_back(
            {{"name", p.name},
             {"scene", p.scene_label},
             {"width", p.width},
             {"height", p.height},
             {"methods", m},
             {"lights", p.lights},
             {"tessellation", p.tessellation},
             {"cutoff", p.cutoffs},
             {"tree_error", p.tree_errors},
             {"tree_min_lights", p.tree_min_lights ? nlohmann::json(*p.tree_min_lights) : nlohmann::json(nullptr)},
             {"density", p.density ? nlohmann::json(*p.density) : nlohmann::json(nullptr)},
             {"light_range", p.light_range ? nlohmann::json(*p.light_range) : nlohmann::json(nullptr)},
             {"lights_are_area_samples", p.area_samples},
             {"precision_study", p.precision_study}});
    }
    return {{"scenes", scenes},
            {"methods", methods},
            {"frames", o.animate > 0 ? o.animate : o.frames},
            {"animate",
             o.animate > 0 ? nlohmann::json({{"frames", o.animate}, {"step_s", animation_step}}) : nlohmann::json(nullptr)},
            {"precision_offsets", o.precision_offsets},
            {"quick", o.quick},
            {"exposure", o.exposure > 0 ? nlohmann::json(o.exposure) : nlohmann::json("auto")},
            {"error_target_flip", o.error_target_flip},
            {"sweep_size", configurations(o).size()},
            {"shard", o.shard_count > 1 ? nlohmann::json({{"index", o.shard_index}, {"count", o.shard_count}})
                                        : nlohmann::json(nullptr)}};
}

void animate_frames(render::RenderOptions& options, const scene::Scene& still, int frames) {
    options.frames = frames;
    options.frame_scene = [still, frames](int frame) {
        scene::Scene moved = still;
        moved.time -= double(frames - 1 - frame) * animation_step;
        return scene::prepare(std::move(moved));
    };
}

namespace {

using Key = std::tuple<size_t, int, int, double>;  // scene, light count, tessellation, offset

// What the rows are compared with, each made once and shared by every configuration that needs it.
class Truths {
public:
    struct Truth {
        std::vector<glm::dvec4> pixels;
        double exposure = 0;  // of the PNGs, PSNR and FLIP
        std::string image;    // its PNG, relative to the results folder
    };

    Truths(const SweepOptions& o, const std::vector<scene::Scene>& bases, render::Renderer& renderer, std::string out_dir)
        : o_(o), bases_(bases), renderer_(renderer), out_dir_(std::move(out_dir)) {}

    // A density preset's cutoff for the configuration's light count, calibrated once per count.
    double density_cutoff(const Configuration& c) {
        const auto key = std::pair(c.scene, c.lights);
        if (!density_cutoffs_.count(key)) {
            scene::Scene lit = configured_scene(bases_[c.scene], {c.method, c.lights, c.tessellation, 0.0}, preset(c));
            scene::expand_light_generators(lit);
            scene::expand_area_lights(lit);
            density_cutoffs_[key] = cutoff_for_density(lit, *preset(c).density);
        }
        return density_cutoffs_[key];
    }

    // Exact geometry, every light, no cutoff: what every method approximates; its PNG is written
    // when first made. Triangle meshes (glTF) have no exact surface beyond their triangles: there
    // the truth is the model on the G-buffer, which leaves the lighting's own error, and since the
    // G-buffer's procedural objects follow the tessellation, there is one truth per tessellation.
    // Area lights count as their samples here (bench --scenes area judges the samples against the
    // integrals). `configured`: the configuration's scene, its lights' ranges not yet assigned.
    const Truth& truth(const Configuration& c, const scene::Scene& configured) {
        const bool meshes = has_triangle_meshes(configured);
        const Key key(c.scene, c.lights, meshes ? c.tessellation : 0, c.offset);
        if (const auto it = truths_.find(key); it != truths_.end()) return it->second;
        scene::Scene exact = configured;
        exact.attenuation.cutoff = 0.0;
        scene::expand_light_generators(exact);
        scene::expand_area_lights(exact);
        Truth t;
        t.pixels = meshes ? render::shade_reference(
                                renderer_.render(scene::prepare(exact), {render::Method::deferred}).gbuffer, exact)
                          : model::shade_exact(exact, model::raycast_scene(exact));
        t.exposure = o_.exposure > 0.0 ? o_.exposure : truth_exposure(t.pixels);
        t.image = "images/" + preset(c).name + "-truth-l" + std::to_string(c.lights) +
                  (c.offset != 0.0 ? "-o" + number_text(c.offset) : "") +
                  (meshes ? "-t" + std::to_string(c.tessellation) : "") + ".png";
        io::write_png_rgb8(out_dir_ + "/" + t.image, preset(c).width, preset(c).height, tone_mapped(t.pixels, t.exposure));
        return truths_.emplace(key, std::move(t)).first->second;
    }

    // deferred-naive at cutoff 0 (every light at full reach) on the configuration's G-buffer: the
    // exact lighting, which the cutoff and the light tree approximate. A row of deferred-naive at
    // cutoff 0 hands its frame in (keep_exact_lighting); another configuration that needs it first
    // renders it, so a shard computes it where another shard renders it: the rows do not depend on
    // how the sweep was split.
    void keep_exact_lighting(const Configuration& c, const std::vector<float>& rgba) {
        exact_lighting_[key_of(c)] = as_pixels(rgba);
    }
    const std::vector<glm::dvec4>& exact_lighting(const Configuration& c) {
        const Key key = key_of(c);
        if (!exact_lighting_.count(key)) exact_lighting_[key] = as_pixels(untimed_frame(naive(c), std::nullopt));
        return exact_lighting_[key];
    }

    // deferred-naive at step `step` of the flicker measure's camera path.
    const std::vector<float>& path_exact(const Configuration& c, int step) {
        const auto key = std::tuple(c.scene, c.lights, c.tessellation, step);
        if (!path_exact_.count(key)) path_exact_[key] = untimed_frame(naive(c), step);
        return path_exact_[key];
    }

    // One frame of the configuration, untimed: as configured, or at `path_step` of the flicker
    // measure's camera path (at its size).
    std::vector<float> untimed_frame(const Configuration& c, std::optional<int> path_step) {
        scene::Scene s = configured_scene(bases_[c.scene], c, preset(c));
        if (path_step) {
            s.width = std::min(s.width, 160), s.height = std::min(s.height, 90);
            orbit(s, *path_step * flicker_step_degrees);
        }
        return renderer_.render(scene::prepare(std::move(s)), {c.method, 1, true, 0, false}).color;
    }

private:
    const ScenePreset& preset(const Configuration& c) const { return o_.scenes[c.scene]; }
    static Key key_of(const Configuration& c) { return Key(c.scene, c.lights, c.tessellation, c.offset); }
    static Configuration naive(Configuration c) {
        c.method = render::Method::deferred_naive;
        c.cutoff = 0.0, c.tree_error = 0.0;
        return c;
    }

    const SweepOptions& o_;
    const std::vector<scene::Scene>& bases_;
    render::Renderer& renderer_;
    const std::string out_dir_;
    std::map<Key, Truth> truths_;
    std::map<std::pair<size_t, int>, double> density_cutoffs_;
    std::map<Key, std::vector<glm::dvec4>> exact_lighting_;
    std::map<std::tuple<size_t, int, int, int>, std::vector<float>> path_exact_;
};

// Flicker along the short camera path: the pixels whose exact image is stable but whose frame
// changes by more than 1/255 beyond it (tone-mapped as the PNGs), summed over the frame pairs.
Flicker path_flicker(const Configuration& c, Truths& truths, double exposure) {
    Flicker sum;
    std::vector<float> previous;
    std::vector<glm::dvec4> previous_exact;
    for (int f = 0; f < flicker_frames; ++f) {
        std::vector<float> current = truths.untimed_frame(c, f);
        std::vector<glm::dvec4> current_exact = as_pixels(truths.path_exact(c, f));
        if (f > 0) {
            const Flicker step = flicker(previous, previous_exact, current, current_exact, exposure);
            sum.stable += step.stable;
            sum.flickering += step.flickering;
            sum.max_excess_255 = std::max(sum.max_excess_255, step.max_excess_255);
        }
        previous = std::move(current);
        previous_exact = std::move(current_exact);
    }
    return sum;
}

std::optional<PassTimes> pass_times(const render::Frame& frame, const std::string& name) {
    for (const render::PassTime& p : frame.passes)
        if (p.name == name) return PassTimes{p.median_ms, p.min_ms, p.max_ms};
    return std::nullopt;
}

template <class T>
std::optional<T> only_if(bool condition, T value) {
    return condition ? std::optional<T>(value) : std::nullopt;
}

// One configuration rendered, timed and compared: its row, and its images in out_dir/images.
Row measure(const SweepOptions& o, Configuration c, const scene::Scene& sized, Truths& truths, render::Renderer& renderer,
            const std::string& out_dir, const Progress& progress, size_t k, size_t total) {
    const ScenePreset& preset = o.scenes[c.scene];
    if (preset.density) c.cutoff = truths.density_cutoff(c);
    progress(k, total, c);
    scene::Scene configured = configured_scene(sized, c, preset);
    const Truths::Truth& truth = truths.truth(c, configured);
    render::RenderOptions options{c.method, o.frames, true, 1, c.gbuffer_fp16};
    if (o.animate > 0) animate_frames(options, configured, o.animate);
    // Moved, not copied: the lights are held once here and once by the renderer.
    const scene::PreparedScene prepared = scene::prepare(std::move(configured));

    const auto start = std::chrono::steady_clock::now();
    const render::Frame frame = renderer.render(prepared, options);
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    const bool tree = c.method == render::Method::deferred_tree;
    const bool gpu_lighting = render::method_passes(c.method).lighting;
    if (c.method == render::Method::deferred_naive && c.cutoff == 0.0 && !c.gbuffer_fp16)
        truths.keep_exact_lighting(c, frame.color);
    const bool naive_in_sweep =
        std::find(preset.methods.begin(), preset.methods.end(), render::Method::deferred_naive) != preset.methods.end() &&
        !preset.density;
    const bool against_exact =
        naive_in_sweep && gpu_lighting && c.method != render::Method::deferred_naive && !c.gbuffer_fp16 && c.offset == 0.0;

    Row r;
    r.id = row_id(o, c);
    r.index = c.index;
    r.scene = preset.name;
    r.method = render::method_name(c.method);
    r.lights = c.lights, r.tessellation = c.tessellation;
    r.cutoff = c.cutoff;
    r.tree_error = only_if(tree, c.tree_error);
    r.tree_shading = only_if(tree, std::string(frame.shaded_as == render::Method::deferred_tree ? "cut"
                                               : frame.shaded_as == render::Method::deferred    ? "culled-lists"
                                                                                                : "every-light"));
    r.gbuffer_precision = only_if(render::is_deferred(c.method), std::string(frame.gbuffer_fp16 ? "fp16" : "fp32"));
    r.offset = c.offset;
    r.gbuffer_bytes_per_pixel = frame.gbuffer_bytes_per_pixel;
    r.width = preset.width, r.height = preset.height;
    r.gbuffer_ms = pass_times(frame, "gbuffer");
    r.culling_ms = pass_times(frame, "culling");
    r.light_cut_ms = pass_times(frame, "light_cut");
    r.light_tree_build_ms = pass_times(frame, "light_tree_build");
    r.light_tree_host_ms = only_if(tree, frame.light_tree_host_build.median_ms);
    r.lighting_ms = pass_times(frame, "lighting");
    r.forward_ms = pass_times(frame, "forward");
    r.total_ms = {frame.total.median_ms, frame.total.min_ms, frame.total.max_ms};
    r.wall_ms = wall_ms;
    r.exposure = truth.exposure;

    const ImageError e = compare_images(frame.color, truth.pixels, truth.exposure);
    r.rmse = e.rmse, r.max_abs_error = e.max_abs, r.psnr_db = e.psnr_db, r.non_finite = e.non_finite;
    if (against_exact) {
        const std::vector<glm::dvec4>& exact = truths.exact_lighting(c);
        const ImageError lighting_error = compare_images(frame.color, exact, truth.exposure);
        r.rmse_vs_exact = lighting_error.rmse;
        r.max_vs_exact = lighting_error.max_abs;
        r.max_relative_vs_exact = max_relative_error(frame.color, exact);
        // Seams: the steps at the tiles' borders beyond the exact image's, in the PNGs' tone map.
        const TileSeams seams = tile_seams(frame.color, exact, preset.width, preset.height, TILE_SIZE, truth.exposure);
        r.tile_seams = seams.above;
        r.tile_seam_max = seams.max_excess_255;
        if (tree) {
            const Flicker f = path_flicker(c, truths, truth.exposure);
            r.flicker_pixels = f.flickering, r.flicker_stable_pixels = f.stable, r.flicker_max = f.max_excess_255;
        }
    }
    // deferred-tree's proven bound of the same quantity, per pixel (its greatest and mean).
    const render::LightingStats& st = frame.stats;
    r.error_bound_max = only_if(!frame.error_bound.empty(), st.error_bound_max);
    r.error_bound_mean = only_if(!frame.error_bound.empty(), st.error_bound_mean);
    if (gpu_lighting) r.gbuffer_max_error = gbuffer_error(frame, prepared.scene(), 4096);
    r.evaluations = st.evaluated, r.in_range = st.in_range;
    if (st.evaluated > 0) r.culling_efficiency = double(st.in_range) / double(st.evaluated);
    r.evaluations_per_s = evaluations_per_s(frame);
    r.mean_lights_per_tile = st.mean_lights_per_tile;
    r.coarse_list_tiles = st.coarse_list_tiles, r.overflow_tiles = st.overflow_tiles;
    r.own_cut_tiles = st.own_cut_tiles, r.all_lights_pixels = st.all_lights_pixels;
    r.lights_below_cutoff = frame.lights_below_cutoff;

    const std::string prefix = "images/" + preset.name + "-" + c.id();  // images/ holds files only
    r.image = {prefix + ".png"}, r.error_map = {prefix + "_error.png"}, r.truth_image = {truth.image};
    io::write_png_preview(out_dir + "/" + r.image.path, preset.width, preset.height, frame.color, truth.exposure);
    io::write_png_rgb8(out_dir + "/" + r.error_map.path, preset.width, preset.height,
                       error_heat_map(frame.color, truth.pixels, e.peak));
    return r;
}

}  // namespace

nlohmann::json run_sweep(const SweepOptions& o, const gpu::Context& ctx, const std::string& out_dir,
                         const Progress& progress) {
    // Each scene once, at its preset's size.
    std::vector<scene::Scene> bases;
    for (const ScenePreset& p : o.scenes) {
        scene::Scene base = p.scene_file ? scene::load_scene_file(*p.scene_file) : scene::default_scene();
        if (p.density && has_triangle_meshes(base))
            throw std::invalid_argument("--density calibrates on the exact surfaces of procedural objects; " + base.source +
                                        " has triangle meshes: give --cutoff instead");
        base.width = p.width;
        base.height = p.height;
        if (p.tree_min_lights) base.tree_min_lights = *p.tree_min_lights;
        bases.push_back(std::move(base));
    }
    std::filesystem::create_directories(std::filesystem::path(out_dir) / "images");

    render::Renderer renderer(ctx);
    Truths truths(o, bases, renderer, out_dir);
    const std::vector<Configuration> configs = shard_configurations(o);
    nlohmann::json rows = nlohmann::json::array();
    for (size_t k = 0; k < configs.size(); ++k)
        rows.push_back(row_json(
            measure(o, configs[k], bases[configs[k].scene], truths, renderer, out_dir, progress, k, configs.size())));
    return rows;
}

void set_ceiling_fractions(nlohmann::json& configurations, double ceiling_evaluations_per_s) {
    for (nlohmann::json& row : configurations)
        if (row["evaluations_per_s"].is_number() && ceiling_evaluations_per_s > 0.0)
            row["ceiling_fraction"] = row["evaluations_per_s"].get<double>() / ceiling_evaluations_per_s;
}

}  // namespace bench
