// Scene files: JSON text -> scene::Scene, validated. The format is described in docs/scene-format.md.
#pragma once

#include <string>
#include <string_view>

#include "scene/scene.h"
#include "scene/scene_budget.h"
#include "scene/scene_error.h"

namespace scene {

// Parses scene JSON text. `source` names the file in every error message and becomes Scene::source.
// A glTF file it names is read within `budget` (scene_budget.h).
Scene parse_scene_json(std::string_view text, const std::string& source, const MemoryBudget& budget = {});

// Reads and parses a file of at most max_scene_file_bytes (or a glTF file, within `budget`); a
// missing, unreadable or oversized file is a SceneError too.
Scene load_scene_file(const std::string& path, const MemoryBudget& budget = {});

}  // namespace scene
