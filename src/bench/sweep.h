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

struct SweepOptions {
    std::optional<std::string> scene_file;  // none: the embedded default scene
    std::vector<render::Method> methods;
    std::vector<int> lights;         // point lights generated over the scene's bounds
    std::vector<int> tessellation;   // applied to every object
    std::vector<double> cutoffs;     // swept for the tiled method only; the others run at cutoff 0
    std::vector<double> tree_errors = {0.05, 0.2};  // the light tree's bound E, swept for deferred-tree
    // Instead of `cutoffs`: per light count, the cutoff that gives about this many lights in range
    // of a surface point on average (calibrated on ray-cast points), used by every method.
    std::optional<double> density;
    // The G-buffer precision study: the tiled method at the second light count (or the only one),
    // the middle tessellation and cutoff 0, with positions and normals in fp32 and fp16, the scene
    // at the origin and moved `precision_offsets` away along x and z.
    bool precision_study = true;
    std::vector<double> precision_offsets = {0.0, 1e4};
    int width = 320, height = 180;
    int frames = 3;
    bool quick = false;
    double exposure = 0.0;           // tone mapping of PNGs, PSNR and FLIP; 0 = per light count, from the truth
    double error_target_flip = 0.05; // for the report's recommendation
};

// The default sweep (`shadelab bench` with no arguments), or the seconds-long one (--quick).
SweepOptions default_sweep(bool quick);

struct Configuration {
    render::Method method;
    int lights;
    int tessellation;
    double cutoff;
    bool gbuffer_fp16 = false;
    double offset = 0.0;     // the whole scene moved by (offset, 0, offset)
    double tree_error = 0.0; // deferred-tree's E
    std::string id() const;  // e.g. "deferred-l256-t32-c0.01", "deferred-l256-t32-c0-fp16-o10000",
                             // "deferred-tree-l4096-t32-c0-e0.05"
};

std::vector<Configuration> configurations(const SweepOptions& options);

// Called before each configuration: index, total, the configuration.
using Progress = std::function<void(size_t, size_t, const Configuration&)>;

// Runs the sweep; images go to out_dir/images. Returns results.json's content
// (docs/bench-results.md describes every field).
nlohmann::json run_sweep(const SweepOptions& options, const gpu::Context& ctx, const std::string& out_dir,
                         const Progress& progress);

// Sets each configuration's `ceiling_fraction`: its lighting pass's evaluations per second over
// the arithmetic ceiling measured on the same device (bench/roofline.h).
void set_ceiling_fractions(nlohmann::json& configurations, double ceiling_evaluations_per_s);

// The columns of results.csv, in order, and one row of them from a configuration's JSON.
std::vector<std::string> csv_columns();
std::string csv_row(const nlohmann::json& configuration);

}  // namespace bench
