// How many point lights an area light needs (`bench --scenes area`): a scene of area lights at a
// growing number of samples, every method, each image's error against the area lights' exact
// image split into the sampling error (finite samples, every sample exact: deferred-naive against
// the integrals) and the method's own (against deferred-naive at the same samples), with its time.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "scene/scene.h"

namespace gpu {
struct Context;
}

namespace bench {

struct AreaStudyOptions {
    std::vector<int> samples = {16, 64, 256, 1024, 4096, 16384};  // per area light
    std::vector<render::Method> methods = {render::Method::deferred_naive, render::Method::deferred,
                                           render::Method::deferred_tree,  render::Method::flat,
                                           render::Method::gouraud,        render::Method::forward_phong};
    std::vector<double> cutoffs = {0.0, 1e-4};  // the tiled method's (deferred)
    std::vector<double> tree_errors = {0.05};   // deferred-tree's E
    int width = 320, height = 180;
    int frames = 3;
};

// The study on each of `scenes` (its area lights' sample counts replaced by each of
// options.samples): {"scenes": [{"scene", "exact", "exact_image", "exposure",
// "first_samples_within_1pct_rmse"}], "rows": [...]}, one row a configuration, in order. Each
// configuration's PNG, and each scene's exact image's, go to out_dir/images/ at that scene's
// exposure (truth_exposure of the exact image), for the report's FLIP. `progress(k, n, id)`
// before each configuration.
nlohmann::json run_area_study(const gpu::Context& ctx, const std::vector<scene::Scene>& scenes,
                              const AreaStudyOptions& options, const std::string& out_dir,
                              const std::function<void(size_t, size_t, const std::string&)>& progress);

// The rows as CSV, a header line first.
std::string area_study_csv(const nlohmann::json& rows);

}  // namespace bench
