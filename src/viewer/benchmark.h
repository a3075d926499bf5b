// `shadelab view --benchmark SECONDS`: a fixed camera path (one turn about the scene camera's
// target, over the run), the frame times of every frame after the warm-up, and the file and line
// they are written to.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace viewer {

// The first frames compile pipelines and fill caches: left out of every statistic.
constexpr size_t benchmark_warmup_frames = 2;

// The horizontal drag (CameraController::orbit's pixels, a drag of `height` being half a turn) that
// puts the camera `fraction` (0 to 1) of the way round its turn.
double benchmark_orbit_pixels(double fraction, int height);

struct BenchmarkRun {
    double seconds = 0;  // asked for
    double wall_s = 0;   // from the end of the warm-up to the last frame's end
    std::string scene, method, device, driver;
    uint32_t lights = 0, width = 0, height = 0;
    bool vsync = true, overlay = true;
    std::vector<double> gpu_frame_ms;                    // every finished frame, in order
    std::vector<double> cpu_frame_ms;                    // from one frame's start to the next's
    std::map<std::string, std::vector<double>> pass_ms;  // per pass, the presentation too, every frame
};

// The q-quantile (0 to 1, nearest rank) of `values`; 0 for none.
double quantile(std::vector<double> values, double q);

// The benchmark file's contents (docs/viewer.md lists its fields). Throws std::runtime_error when
// no frame finished after the warm-up.
nlohmann::json benchmark_json(const BenchmarkRun& run);
// One line: frames, fps, the GPU frame's median and tails, the presentation's share of the frame.
std::string benchmark_line(const nlohmann::json& result);

}  // namespace viewer
