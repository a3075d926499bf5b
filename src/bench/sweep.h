// The benchmark sweep: every configuration rendered, timed and compared with the ground truth.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "scene/scene.h"

namespace gpu {
struct Context;
}

namespace bench {

// One scene of a sweep, with the size, lights, tessellations and methods of the regime it is
// there to show (the default sweep has one per regime; `--scene` makes a sweep of one).
struct ScenePreset {
    std::string name;                       // the rows' `scene` column and their ids' prefix
    std::optional<std::string> scene_file;  // none: the embedded default scene
    std::string scene_label;                // the scene as results.json names it
    std::vector<render::Method> methods;
    std::vector<int> lights;    // point lights generated over the scene's bounds, or
                                // with area_samples, the samples of each area light
    bool area_samples = false;  // `lights` sets the scene's area lights' samples
    // The scene's own lights, not replaced (their layout is the case: clusters, a line); `lights`
    // then holds their count, for the rows' `lights` column (set_own_light_count).
    bool own_lights = false;
    std::vector<int> tessellation;                  // applied to every object
    std::vector<double> cutoffs;                    // swept for the tiled method only; the others run at cutoff 0
    std::vector<double> tree_errors = {0.05, 0.2};  // the light tree's bound E, swept for deferred-tree
    std::optional<int> tree_min_lights;             // none: the scene's (Scene::tree_min_lights)
    // Instead of `cutoffs`: per light count, the cutoff that gives about this many lights in range
    // of a surface point on average (calibrated on ray-cast points), used by every method.
    std::optional<double> density;
    // The generated lights' range (the window of docs/model.md), part of the scene and so of its
    // truth; none: every light reaches everywhere, unless a cutoff stops it.
    std::optional<double> light_range;
    // The G-buffer precision study: the tiled method at the second light count (or the only one),
    // the middle tessellation and cutoff 0, with positions and normals in fp32 and fp16, the scene
    // at the origin and moved `precision_offsets` away along x and z.
    bool precision_study = false;
    int width = 320, height = 180;
};

// The stress scenes (assets/stress/): where the light tree is hard pressed, each at its own lights,
// with deferred-naive, deferred and deferred-tree at the default E: `bench --scenes stress`, or
// each by its name. Not in the default sweep.
std::vector<ScenePreset> stress_presets(bool quick, const std::string& assets_dir);

// Where `p` keeps the scene's own lights (own_lights), sets its `lights` to their count in `scene`,
// its explicit point lights and its generators'; does nothing otherwise.
void set_own_light_count(ScenePreset& p, const scene::Scene& scene);

// The seconds between two frames of an animation (bench --animate N).
inline constexpr double animation_step = 1.0 / 30.0;

// `options` made to render `frames` timed frames of `still`'s moving lights, animation_step apart
// and ending at its time: the frame read back is the instant its ground truth (or the scale
// study's sampled check) shows. Each frame uploads its lights, and deferred-tree refits its tree.
void animate_frames(render::RenderOptions& options, const scene::Scene& still, int frames);

struct SweepOptions {
    std::vector<ScenePreset> scenes;
    std::vector<double> precision_offsets = {0.0, 1e4};
    int frames = 3;
    // Frames of the lights' motion per configuration (bench --animate N, animate_frames), in place
    // of `frames` still ones. 0: still frames.
    int animate = 0;
    bool quick = false;
    double exposure = 0.0;            // tone mapping of PNGs, PSNR and FLIP; 0 = per light count, from the truth
    double error_target_flip = 0.05;  // for the report's recommendation
    // Run only every shard_count-th configuration, from the shard_index-th (1-based): --shard K/N.
    int shard_index = 1, shard_count = 1;
};

// The default sweep (`shadelab bench` with no arguments), or the seconds-long one (--quick):
// the default scene, and `assets_dir`'s many_lights.json (with a range and at full reach),
// narrow_highlights.json and area_lights.json (bench/sweep_presets.cpp).
SweepOptions default_sweep(bool quick, const std::string& assets_dir);

struct Configuration {
    render::Method method;
    int lights;
    int tessellation;
    double cutoff;
    bool gbuffer_fp16 = false;
    double offset = 0.0;      // the whole scene moved by (offset, 0, offset)
    double tree_error = 0.0;  // deferred-tree's E
    size_t scene = 0;         // index into SweepOptions::scenes
    size_t index = 0;         // position in the whole sweep (all shards)
    // Within its scene, e.g. "deferred-l256-t32-c0.01", "deferred-l256-t32-c0-fp16-o10000",
    // "deferred-tree-l4096-t32-c0-e0.05"; a row's id is "<scene>/" and this.
    std::string id() const;
};

// Every configuration of the sweep, all shards, in order.
std::vector<Configuration> configurations(const SweepOptions& options);
// Those of the shard the options name.
std::vector<Configuration> shard_configurations(const SweepOptions& options);
// The row id: "<scene name>/<configuration id>".
std::string row_id(const SweepOptions& options, const Configuration& c);

// Called before each configuration: index, total, the configuration.
using Progress = std::function<void(size_t, size_t, const Configuration&)>;

// Runs the sweep; images go to out_dir/images. Returns results.json's content
// (docs/bench-results.md describes every field).
nlohmann::json run_sweep(const SweepOptions& options, const gpu::Context& ctx, const std::string& out_dir,
                         const Progress& progress);

// Sets each configuration's `ceiling_fraction`: its lighting pass's evaluations per second over
// the arithmetic ceiling measured on the same device (bench/roofline.h).
void set_ceiling_fractions(nlohmann::json& configurations, double ceiling_evaluations_per_s);

// results.json's "parameters": the scenes and every setting that decides the rows.
nlohmann::json sweep_parameters(const SweepOptions& options);

}  // namespace bench
