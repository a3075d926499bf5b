// JSON reports of a render: scene.json (every parameter used) and timings.json (per-pass GPU times).
// Written by io/render_output.cpp through io::write_json.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "render/sampled_reference.h"
#include "scene/prepared_scene.h"
#include "scene/scene.h"

namespace render {

// `scene` as rendered: every light a file listed (PointLight::generated false) with L_i after
// intensity and its range as assigned, and the generators that made the rest, by their parameters
// and seed (which remake them bit for bit). `exposure`: color.png's, recorded as image.exposure
// (none: the scene's own, if it has one).
nlohmann::json scene_report(const scene::PreparedScene& prepared, std::optional<double> exposure = std::nullopt);

struct RunInfo {
    std::string device, driver;
    int validation_errors = 0, validation_warnings = 0;
    bool validated = false;
};

// `png_exposure`: the multiplier color.png was tone-mapped with; `sampled`: the frame against the
// exact image on sampled pixels, where it was checked (`sampled_reference`).
nlohmann::json timings_report(const Frame& frame, const RunInfo& run, double png_exposure,
                              const SampledCheck* sampled = nullptr);

}  // namespace render
