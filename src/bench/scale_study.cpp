#include "bench/scale_study.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "bench/sweep.h"
#include "render/renderer.h"
#include "render/sampled_reference.h"
#include "scene/lights.h"
#include "scene/prepared_scene.h"

namespace bench {
namespace {

// The process's peak resident memory so far. The counts run in increasing order, so after a
// configuration it is that count's peak (or an earlier, smaller count's, never a later one's).
double peak_rss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

double passes_but_gbuffer_ms(const render::Frame& f) {
    double ms = 0;
    for (const render::PassTime& p : f.passes)
        if (p.name != "gbuffer") ms += p.median_ms;
    return ms;
}

}  // namespace

double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
        if (!(x[i] > 0.0) || !(y[i] > 0.0) || !std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
        const double lx = std::log(x[i]), ly = std::log(y[i]);
        n += 1, sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    const double d = n * sxx - sx * sx;
    if (n < 2 || !(d > 1e-12 * n * sxx)) return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / d;
}

nlohmann::json run_scale_study(const gpu::Context& ctx, const scene::Scene& base, const ScaleStudyOptions& o,
                               const std::function<void(size_t, size_t, const std::string&)>& progress) {
    std::vector<int> counts = o.lights;
    std::sort(counts.begin(), counts.end());
    size_t total = 0;
    for (int n : counts) total += n <= o.naive_up_to ? 2 : 1;
    render::Renderer renderer(ctx);
    nlohmann::json rows = nlohmann::json::array();
    // Per method, per pass (and "frame": every pass but the G-buffer): the counts and the times.
    std::map<std::string, std::map<std::string, std::pair<std::vector<double>, std::vector<double>>>> series;
    size_t k = 0;
    for (int count : counts) {
        scene::Scene s = base;
        s.width = o.width, s.height = o.height;
        scene::replace_lights(s, count);
        if (o.animate > 0) s.light_generators[0].motion = {scene::MotionKind::drift, 2.0};
        s.attenuation.cutoff = 0.0;  // every light at full reach: the image the sampled check holds it to
        s.tree_error = o.tree_error;
        s.tree_min_lights = 0;  // the cut at every count, also where every light would cost less
        const auto prepare_start = std::chrono::steady_clock::now();
        const scene::PreparedScene prepared = scene::prepare(s);
        const double prepare_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prepare_start).count();
        std::vector<render::Method> methods{render::Method::deferred_tree};
        if (count <= o.naive_up_to) methods.push_back(render::Method::deferred_naive);
        for (render::Method method : methods) {
            const std::string name = render::method_name(method);
            progress(k++, total, std::to_string(count) + " lights, " + name);
            const auto start = std::chrono::steady_clock::now();
            // One untimed frame first: pipelines compile at their first use.
            render::RenderOptions options{method, o.frames, true, 1};
            if (o.animate > 0) animate_frames(options, s, o.animate);
            const render::Frame f = renderer.render(prepared, options);
            const double render_ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
            const render::SampledCheck check = render::check_sampled_pixels(f, prepared.scene(), o.check_pixels);
            nlohmann::json passes = nlohmann::json::object();
            for (const render::PassTime& p : f.passes) {
                passes[p.name] = p.median_ms;
                series[name][p.name].first.push_back(double(f.light_count));
                series[name][p.name].second.push_back(p.median_ms);
            }
            const double lighting = passes_but_gbuffer_ms(f);
            series[name]["frame"].first.push_back(double(f.light_count));
            series[name]["frame"].second.push_back(lighting);
            nlohmann::json row = {{"lights", f.light_count},
                                  {"method", name},
                                  {"tree_error", method == render::Method::deferred_tree ? o.tree_error : 0.0},
                                  {"passes_ms", passes},
                                  {"lighting_ms", lighting},
                                  {"light_tree_host_ms", f.light_tree_host_build.median_ms},
                                  {"prepare_ms", prepare_ms},
                                  {"render_wall_ms", render_ms},
                                  {"evaluations", f.stats.evaluated},
                                  {"peak_rss_mb", peak_rss_mb()},
                                  {"sampled_pixels", check.compared},
                                  {"sampled_max_relative", check.max_relative},
                                  {"sampled_mean_relative", check.mean_relative},
                                  {"sampled_model_ms", check.ms}};
            if (method == render::Method::deferred_tree) {
                row["error_bound_max"] = f.stats.error_bound_max;
                row["sampled_max_bound"] = check.max_bound;
                row["sampled_over_bound"] = check.over_bound;
                row["own_cut_pixels"] = f.stats.own_cut_pixels;
                row["all_lights_pixels"] = f.stats.all_lights_pixels;
            }
            rows.push_back(row);
        }
    }
    nlohmann::json slopes = nlohmann::json::object();
    for (const auto& [method, passes] : series)
        for (const auto& [pass, xy] : passes) {
            const double slope = log_log_slope(xy.first, xy.second);
            slopes[method][pass] = std::isfinite(slope) ? nlohmann::json(slope) : nlohmann::json(nullptr);
        }
    return {{"rows", rows}, {"slopes", slopes}};
}

std::string scale_study_csv(const nlohmann::json& rows) {
    const std::vector<std::string> columns = {"lights",
                                              "method",
                                              "tree_error",
                                              "lighting_ms",
                                              "light_tree_host_ms",
                                              "prepare_ms",
                                              "render_wall_ms",
                                              "evaluations",
                                              "peak_rss_mb",
                                              "sampled_pixels",
                                              "sampled_max_relative",
                                              "sampled_mean_relative",
                                              "error_bound_max",
                                              "sampled_over_bound"};
    const std::vector<std::string> passes = {"gbuffer", "culling", "light_cut", "lighting"};
    std::ostringstream out;
    for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
    for (const std::string& p : passes) out << "," << p << "_ms";
    out << "\n";
    for (const nlohmann::json& r : rows) {
        for (size_t c = 0; c < columns.size(); ++c) {
            const auto v = r.find(columns[c]);
            out << (c ? "," : "") << (v == r.end() ? "" : v->is_string() ? v->get<std::string>() : v->dump());
        }
        for (const std::string& p : passes) {
            const auto v = r["passes_ms"].find(p);
            out << "," << (v == r["passes_ms"].end() ? "" : v->dump());
        }
        out << "\n";
    }
    return out.str();
}

}  // namespace bench
