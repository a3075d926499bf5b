// JSON reports of a render: scene.json (every parameter used) and timings.json (per-pass GPU times).
// Written by io/render_output.cpp through io::write_json.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "render/renderer.h"
#include "scene/scene.h"

namespace render {

// `scene` as rendered: generators expanded, so every light is listed with L_i after intensity.
// `exposure`: color.png's, recorded as image.exposure (none: the scene's own, if it has one).
nlohmann::json scene_report(const scene::Scene& scene, std::optional<double> exposure = std::nullopt);

struct RunInfo {
    std::string device, driver;
    int validation_errors = 0, validation_warnings = 0;
    bool validated = false;
};

nlohmann::json timings_report(const Frame& frame, const RunInfo& run);

}  // namespace render
