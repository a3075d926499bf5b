// JSON files of the outputs (timings.json, scene.json, results.json, roofline.json).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace io {

// Writes `json` indented, through PATH.partial renamed into place; throws IoError naming the path
// on failure.
void write_json(const std::string& path, const nlohmann::json& json);

}  // namespace io
