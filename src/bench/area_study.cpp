#include "bench/area_study.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "bench/metrics.h"
#include "io/image_files.h"
#include "render/reference_shading.h"
#include "scene/prepared_scene.h"

namespace bench {
namespace {

// Of frame against truth, over covered pixels: RMS and largest difference relative to the truth's
// peak, and the largest relative to the pixel where the pixel is above 1e-3 of the peak (below,
// a ratio of near-zero values says little; the floor is stated with the numbers).
struct Error {
    double rmse = 0, max_abs = 0, max_relative = 0;
    int non_finite = 0;
};
Error error_of(const std::vector<float>& rgba, const std::vector<glm::dvec4>& truth) {
    Error e;
    double peak = 0, squares = 0;
    size_t count = 0;
    for (const glm::dvec4& t : truth) peak = std::max({peak, t.r, t.g, t.b});
    for (size_t i = 0; i < truth.size(); ++i) {
        if (truth[i].a == 0) continue;
        for (int c = 0; c < 3; ++c) {
            const double v = rgba[4 * i + size_t(c)];
            if (!std::isfinite(v)) {
                ++e.non_finite;
                continue;
            }
            const double d = std::abs(v - truth[i][c]);
            squares += d * d;
            ++count;
            e.max_abs = std::max(e.max_abs, d);
            if (truth[i][c] > 1e-3 * peak) e.max_relative = std::max(e.max_relative, d / truth[i][c]);
        }
    }
    if (peak > 0) e.rmse = std::sqrt(squares / double(std::max<size_t>(count, 1))) / peak, e.max_abs /= peak;
    return e;
}

std::vector<glm::dvec4> as_truth(const std::vector<float>& rgba) {
    std::vector<glm::dvec4> out(rgba.size() / 4);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
    return out;
}

// Every pass but the G-buffer's (the same in every deferred method; the forward methods have
// none): the cost of the lighting.
double lighting_ms(const render::Frame& f) {
    double ms = 0;
    for (const render::PassTime& p : f.passes)
        if (p.name != "gbuffer") ms += p.median_ms;
    return ms;
}

struct Setting {
    render::Method method;
    double cutoff = 0, tree_error = 0;
    std::string label() const {
        std::ostringstream s;
        s << render::method_name(method);
        if (method == render::Method::deferred) s << " c" << cutoff;
        if (method == render::Method::deferred_tree) s << " E" << tree_error;
        return s.str();
    }
};

// "assets/area_lights.json" -> "area_lights": the scene's part of its images' names.
std::string stem_of(const std::string& source) {
    std::string stem = std::filesystem::path(source).stem().string();
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return stem.empty() ? "scene" : stem;
}

// "deferred c0.0001" -> "deferred-c0.0001".
std::string file_label(const std::string& label) {
    std::string out = label;
    std::replace(out.begin(), out.end(), ' ', '-');
    return out;
}

}  // namespace

nlohmann::json run_area_study(const gpu::Context& ctx, const std::vector<scene::Scene>& scenes, const AreaStudyOptions& o,
                              const std::string& out_dir,
                              const std::function<void(size_t, size_t, const std::string&)>& progress) {
    std::vector<Setting> settings{{render::Method::deferred_naive}};  // always: the method error's reference
    for (render::Method m : o.methods) {
        if (m == render::Method::deferred)
            for (double c : o.cutoffs) settings.push_back({m, c, 0});
        else if (m == render::Method::deferred_tree)
            for (double e : o.tree_errors) settings.push_back({m, 0, e});
        else if (m != render::Method::deferred_naive)  // the forward methods: one setting each
            settings.push_back({m});
    }
    std::filesystem::create_directories(out_dir + "/images");
    render::Renderer renderer(ctx);
    nlohmann::json rows = nlohmann::json::array(), scenes_json = nlohmann::json::array();
    size_t k = 0;
    const size_t total = scenes.size() * o.samples.size() * settings.size();
    for (const scene::Scene& base : scenes) {
        if (base.area_lights.empty()) throw std::runtime_error(base.source + ": the area-light study needs area lights");
        const std::string stem = stem_of(base.source);
        nlohmann::json scene_json = {{"scene", base.source}, {"area_lights", base.area_lights.size()}};
        std::vector<glm::dvec4> exact;
        double exposure = 1.0;
        const size_t first_row = rows.size();
        for (int samples : o.samples) {
            scene::Scene s = base;
            s.width = o.width, s.height = o.height;
            for (scene::AreaLight& a : s.area_lights) a.samples = samples;
            std::vector<glm::dvec4> naive;
            for (const Setting& setting : settings) {
                progress(k++, total, stem + ", " + std::to_string(samples) + " samples, " + setting.label());
                scene::Scene configured = s;
                configured.attenuation.cutoff = setting.cutoff;
                configured.tree_error = setting.tree_error;
                const scene::PreparedScene prepared = scene::prepare(configured);
                // One untimed frame first: pipelines compile at their first use.
                const render::Frame f = renderer.render(prepared, {setting.method, o.frames, true, 1});
                if (exact.empty()) {
                    // Once a scene: its geometry, and so the G-buffer, is the same at every sample count.
                    double integral_error = 0;
                    const auto start = std::chrono::steady_clock::now();
                    exact = render::shade_reference_integrals(f.gbuffer, prepared, integral_error);
                    exposure = truth_exposure(exact);
                    const std::string image = "images/area-" + stem + "-exact.png";
                    io::write_png_rgb8(out_dir + "/" + image, o.width, o.height, tone_mapped(exact, exposure));
                    scene_json["exact"] = {
                        {"cpu_ms",
                         std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()},
                        {"integral_error_max", integral_error}};
                    scene_json["exact_image"] = image;
                    scene_json["exposure"] = exposure;
                }
                if (setting.method == render::Method::deferred_naive) naive = as_truth(f.color);
                const Error to_exact = error_of(f.color, exact), to_naive = error_of(f.color, naive);
                const std::string image =
                    "images/area-" + stem + "-" + std::to_string(samples) + "-" + file_label(setting.label()) + ".png";
                io::write_png_preview(out_dir + "/" + image, o.width, o.height, f.color, exposure);
                nlohmann::json row = {{"scene", base.source},
                                      {"samples", samples},
                                      {"lights", f.light_count},
                                      {"method", render::method_name(setting.method)},
                                      {"setting", setting.label()},
                                      {"cutoff", setting.cutoff},
                                      {"tree_error", setting.tree_error},
                                      {"lighting_ms", lighting_ms(f)},
                                      {"rmse", to_exact.rmse},
                                      {"max_abs", to_exact.max_abs},
                                      {"max_relative", to_exact.max_relative},
                                      {"method_rmse", to_naive.rmse},
                                      {"method_max_relative", to_naive.max_relative},
                                      {"non_finite", to_exact.non_finite},
                                      {"image", image},
                                      {"truth_image", scene_json["exact_image"]},
                                      {"flip_mean", nullptr}};
                if (setting.method == render::Method::deferred_tree) row["error_bound_max"] = f.stats.error_bound_max;
                rows.push_back(row);
            }
        }
        // The fewest samples at which each setting's image is within 1% RMSE of the exact one (FLIP,
        // computed by the report from the PNGs, adds its own).
        nlohmann::json first = nlohmann::json::object();
        for (const Setting& setting : settings) {
            nlohmann::json n = nullptr;
            for (size_t r = first_row; r < rows.size(); ++r)
                if (rows[r]["setting"] == setting.label() && rows[r]["rmse"].get<double>() <= 0.01) {
                    n = rows[r]["samples"];
                    break;
                }
            first[setting.label()] = n;
        }
        scene_json["first_samples_within_1pct_rmse"] = first;
        scenes_json.push_back(scene_json);
    }
    return {{"scenes", scenes_json}, {"rows", rows}};
}

std::string area_study_csv(const nlohmann::json& rows) {
    const std::vector<std::string> columns = {"scene",
                                              "samples",
                                              "lights",
                                              "method",
                                              "setting",
                                              "cutoff",
                                              "tree_error",
                                              "lighting_ms",
                                              "rmse",
                                              "max_abs",
                                              "max_relative",
                                              "method_rmse",
                                              "method_max_relative",
                                              "non_finite",
                                              "flip_mean",
                                              "image"};
    std::ostringstream out;
    for (size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
    out << "\n";
    for (const nlohmann::json& r : rows) {
        for (size_t c = 0; c < columns.size(); ++c) {
            const nlohmann::json& v = r[columns[c]];
            out << (c ? "," : "") << (v.is_string() ? v.get<std::string>() : v.is_null() ? "" : v.dump());
        }
        out << "\n";
    }
    return out.str();
}

}  // namespace bench
