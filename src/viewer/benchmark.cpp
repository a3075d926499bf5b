#include "viewer/benchmark.h"

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace viewer {
namespace {

std::vector<double> after_warmup(const std::vector<double>& values) {
    return values.size() > benchmark_warmup_frames
               ? std::vector<double>(values.begin() + std::ptrdiff_t(benchmark_warmup_frames), values.end())
               : std::vector<double>{};
}

nlohmann::json spread(const std::vector<double>& ms) {
    double sum = 0;
    for (double v : ms) sum += v;
    return {{"median", quantile(ms, 0.5)},
            {"p95", quantile(ms, 0.95)},
            {"p99", quantile(ms, 0.99)},
            {"mean", ms.empty() ? 0.0 : sum / double(ms.size())},
            {"min", ms.empty() ? 0.0 : *std::min_element(ms.begin(), ms.end())},
            {"max", ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end())}};
}

}  // namespace

double benchmark_orbit_pixels(double fraction, int height) {
    return 2.0 * double(std::max(height, 1)) * std::clamp(fraction, 0.0, 1.0);
}

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0.0;
    std::sort(values.begin(), values.end());
    return values[std::min(values.size() - 1, size_t(q * double(values.size())))];
}

nlohmann::json benchmark_json(const BenchmarkRun& run) {
    const std::vector<double> gpu = after_warmup(run.gpu_frame_ms);
    if (gpu.empty())
        throw std::runtime_error("--benchmark: no frame finished after the " + std::to_string(benchmark_warmup_frames) +
                                 " warm-up frames");
    nlohmann::json passes = nlohmann::json::array();
    double present_ms = 0;
    for (const auto& [name, ms] : run.pass_ms) {
        const std::vector<double> measured = after_warmup(ms);
        nlohmann::json p = spread(measured);
        p["name"] = name;
        passes.push_back(p);
        if (name == "present") present_ms = quantile(measured, 0.5);
    }
    const double frame_ms = quantile(gpu, 0.5);
    return {{"benchmark",
             {{"seconds", run.seconds},
              {"warmup_frames", benchmark_warmup_frames},
              {"frames", gpu.size()},
              {"wall_s", run.wall_s},
              {"camera", "one turn about the scene camera's target, at its distance, over the run"}}},
            {"scene", run.scene},
            {"method", run.method},
            {"lights", run.lights},
            {"width", run.width},
            {"height", run.height},
            {"vsync", run.vsync},
            {"overlay", run.overlay},
            {"device", run.device},
            {"driver", run.driver},
            {"fps", run.wall_s > 0 ? double(gpu.size()) / run.wall_s : 0.0},
            {"gpu_frame_ms", spread(gpu)},
            {"cpu_frame_ms", spread(after_warmup(run.cpu_frame_ms))},
            {"passes", passes},
            {"present_share", frame_ms > 0 ? present_ms / frame_ms : 0.0},
            {"gpu_frame_ms_each", gpu}};
}

std::string benchmark_line(const nlohmann::json& r) {
    char line[320];
    const nlohmann::json& g = r["gpu_frame_ms"];
    std::snprintf(line, sizeof line,
                  "benchmark %.3g s, %d frames measured, %.2f fps; GPU frame p50 %.2f, p95 %.2f, p99 %.2f ms; "
                  "presentation %.1f%% of the frame",
                  r["benchmark"]["seconds"].get<double>(), r["benchmark"]["frames"].get<int>(), r["fps"].get<double>(),
                  g["median"].get<double>(), g["p95"].get<double>(), g["p99"].get<double>(),
                  100.0 * r["present_share"].get<double>());
    return line;
}

}  // namespace viewer
