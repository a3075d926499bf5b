// What a frame costs as the light count grows (`bench --scenes scale`): one scene at growing
// light counts, each pass's time, the light tree's build, the light evaluations and the peak
// memory, with each image's error measured on sampled pixels against the CPU double model (every
// light at full reach), and the fitted slope of each pass's time against the count on log-log axes.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/scene.h"

namespace gpu {
struct Context;
}

namespace bench {

struct ScaleStudyOptions {
    std::vector<int> lights = {1024, 4096, 16384, 65536, 262144, 1000000};
    // deferred-naive (every light at every pixel) runs up to this count: beyond, a frame takes
    // minutes on a CPU device.
    int naive_up_to = 16384;
    double tree_error = 1.0;  // deferred-tree's E
    int width = 640, height = 360;
    int frames = 3;
    int check_pixels = 256;  // the sampled reference's pixels
    // Instead of `frames` still ones: frames of the lights drifting (as assets/moving_lights.json),
    // as bench/sweep.h's animate_frames makes them, the sampled check of the last. 0: still.
    int animate = 0;
};

// The study on `base` (its generated lights replaced by each count, every light at full reach):
// {"rows": [...], "slopes": {METHOD: {PASS: slope, ..., "frame": slope}}}, the rows in order of
// the count. `progress(k, n, id)` before each configuration.
nlohmann::json run_scale_study(const gpu::Context& ctx, const scene::Scene& base, const ScaleStudyOptions& options,
                               const std::function<void(size_t, size_t, const std::string&)>& progress);

// The least-squares slope of log(y) against log(x), over the pairs where both are positive; NaN
// for fewer than two such pairs (or all x equal).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y);

// The rows as CSV, a header line first.
std::string scale_study_csv(const nlohmann::json& rows);

}  // namespace bench
