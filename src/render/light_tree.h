// The light tree of the deferred-tree method (docs/methods.md): a bounding-volume hierarchy over
// the point lights, built on the host whenever the scene is uploaded, that the cut pass walks; for
// lights that move, refitted on the GPU over the same topology (render/light_tree_refit_pass.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "scene/scene.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace render {

// The tree as the GPU reads it: GpuTreeNode k at index k (index 0 unused), leaves from leaf_base;
// GpuNodeSpread k for the nodes above the leaves (k < leaf_base), which alone have a spread.
struct LightTreeNodes {
    std::vector<shared::GpuTreeNode> nodes;
    std::vector<uint32_t> leaf_lights;  // leaf slot -> the light it holds, or no_light (the topology)
    std::vector<shared::GpuNodeSpread> spreads;
    std::vector<shared::GpuNodeCone> cones;  // as spreads, where some light is oriented; else empty
    uint32_t leaf_base = 1;                  // a power of two, at least the point light count
    uint32_t lights = 0;                     // point lights in the tree
};

inline constexpr uint32_t no_light = 0xFFFFFFFFu;  // an empty leaf (LightTreeNodes::leaf_lights)

// Splits the lights at the median of their box's longest axis, recursively, into a complete
// binary tree (each half padded with empty leaves): balanced, so the depth is log2 of the light
// count. Positions are relative to `origin` and rounded to float as upload_lights rounds them,
// so a leaf is bit for bit the light the light buffer holds.
LightTreeNodes build_light_tree(const std::vector<scene::PointLight>& lights, glm::dvec3 origin);

struct LightTree {
    gpu::Buffer buffer;
    gpu::BufferView view;  // RGBA32F texels: the nodes, their spreads, their cones (shared.h)
    uint32_t leaf_base = 1, lights = 0;
    bool oriented = false;  // some light is oriented: the buffer holds the nodes' cones
    double build_ms = 0;    // host time of build_light_tree
    // For the refit on the GPU (render/light_tree_refit_pass.h), where the device can (shaderFloat64;
    // the nodes, and the spreads, within a storage buffer each) and no light is oriented (the
    // refit makes no cones):
    // which light each leaf holds, and the double moments of the nodes the refit moves up.
    bool refittable = false;
    gpu::Buffer leaf_lights, moments;
};
LightTree upload_light_tree(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin);

}  // namespace render
