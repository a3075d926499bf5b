// glTF files as scenes: on their own (`--scene model.glb`) or referenced by a scene file ("gltf").
#pragma once

#include <string>

#include "scene/gltf_import.h"
#include "scene/scene.h"

namespace scene {

// Appends an import to `scene`: objects (texture indices shifted past the scene's textures),
// textures, lights and warnings; and its camera, unless `keep_camera`.
void add_gltf(Scene& scene, GltfImport import, bool keep_camera);

// A camera that frames the box [lo, hi]: looking at its centre from the front, above and to the
// right (35 degrees up), far enough for its bounding sphere to fit the vertical field of view.
Camera framing_camera(glm::dvec3 lo, glm::dvec3 hi);

// A glTF file alone as a scene. Without a camera in the file, framing_camera of its bounds;
// without lights, a key and a fill directional light and a little ambient light.
Scene scene_from_gltf(const std::string& path, const MemoryBudget& budget = {});

// .gltf or .glb, by extension (case-insensitive).
bool is_gltf_path(const std::string& path);

}  // namespace scene
