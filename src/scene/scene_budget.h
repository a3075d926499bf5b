// The limits of what a scene may ask for, checked right after the scene is read and before the
// device opens: a scene that cannot fit is refused in a second with one line naming the field,
// instead of failing minutes later with VK_ERROR_OUT_OF_DEVICE_MEMORY or an out-of-memory kill.
// The limits are documented in docs/scene-format.md ("Limits").
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace scene {

constexpr int max_image_edge = 16384;                        // width and height, each
constexpr std::uint64_t max_image_pixels = 4096ull * 4096;   // width x height
constexpr std::uint64_t max_generated_lights = 1000000;      // all light generators together
constexpr std::uint64_t max_scene_file_bytes = 64ull << 20;  // a scene JSON file

// The memory a render may take on the host (lavapipe's device memory is host memory too). Reading
// a scene counts glTF buffers and the accessors decoded from them against it as they are read,
// since a 1 KB glTF file can ask for gigabytes.
struct MemoryBudget {
    std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
    std::string origin;  // how it was chosen, for messages: "--max-memory 2G", "half the memory available; ..."
};

// Half of MemAvailable (/proc/meminfo), else half of the physical memory: what the rest of the
// machine leaves, with room for the driver, the output files and other programs.
MemoryBudget default_memory_budget();

// "the memory budget of 2 GiB (--max-memory 2G)", for messages that refuse something.
std::string describe(const MemoryBudget& budget);

// One part of what a render needs, and the field that sets its size.
struct MemoryNeed {
    std::string field;  // "objects[3].tessellation", "--size", ...
    std::string what;   // "20 objects, 167772160 vertices"
    std::uint64_t bytes = 0;
};

// Host and device memory the render of `scene` at its size takes, by part: lights (generators
// counted unexpanded), vertices, textures, the image and its copies, and (when `light_lists`,
// the tiled method) the tile light-list pool. Upper estimates from the sizes the code allocates.
std::vector<MemoryNeed> estimate_memory(const Scene& scene, bool light_lists, const std::string& size_field);

// Throws SceneError, one line naming `size_field` ("--size", or "FILE: image") and the limit,
// when the image exceeds max_image_edge or max_image_pixels.
void check_image_size(int width, int height, const std::string& size_field);

// check_image_size, then throws SceneError naming the largest part of estimate_memory when the
// total exceeds the budget.
void check_scene_budget(const Scene& scene, const MemoryBudget& budget, bool light_lists, const std::string& size_field);

}  // namespace scene
