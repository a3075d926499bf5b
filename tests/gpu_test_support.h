// Shared by the GPU tests: one validated lavapipe context per test process, and the per-pixel
// comparison of a GPU frame with the CPU double-precision model on the same G-buffer.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include <gtest/gtest.h>

#include "gpu/context.h"
#include "render/renderer.h"
#include "scene/prepared_scene.h"
#include "scene/scene.h"

namespace test_support {

// The validated context (VK_LAYER_KHRONOS_validation + synchronization validation) and a renderer.
struct Gpu {
    std::unique_ptr<gpu::Context> ctx;
    std::unique_ptr<render::Renderer> renderer;
};
Gpu& gpu();

// Base of every GPU test: fails the test on any Vulkan validation error seen in this process.
class GpuTest : public ::testing::Test {
protected:
    void TearDown() override {
        EXPECT_EQ(gpu().ctx->validation->errors, 0) << "Vulkan validation errors (counted over this process)";
    }
};

// `s` rendered by `method` with the shared renderer (fp16: the half-precision G-buffer).
render::Frame render_with(const scene::PreparedScene& s, render::Method method, bool fp16 = false);

// A file's bytes, whole.
std::vector<unsigned char> read_bytes(const std::string& path);

// Error of a frame's RGB against the model on its G-buffer, with the lights and ranges of `scene`,
// the prepared scene the frame was rendered from, relative to the peak of the reference image.
struct Comparison {
    double max_abs_error = 0;       // max over pixels and channels, absolute
    double peak = 0;                // max reference RGB value
    int coverage_mismatches = 0;    // pixels whose A differs
    double max_relative_error = 0;  // max_abs_error / peak
    int non_finite = 0;             // NaN/Inf channels in the GPU image
    int covered_pixels = 0;
};
Comparison compare_with_model(const render::Frame& frame, const scene::PreparedScene& scene);
// The same against a given reference image (RGBA per pixel, as render::shade_reference returns).
Comparison compare_with_reference(const std::vector<float>& color, const std::vector<glm::dvec4>& reference);

// What the GPU lighting may differ from the model on the same surface points, relative to the
// image peak, for the largest shininess in `scene` (docs/model.md, "Precision of the GPU path").
double lighting_tolerance(const scene::Scene& scene);

// The mesh as the GPU draws it: world space, rounded to float once (relative to `origin`).
struct FloatMesh {
    std::vector<glm::dvec3> positions, normals;
    std::vector<uint32_t> indices;
};
FloatMesh gpu_mesh(const scene::Object& object, glm::dvec3 origin);

// Barycentric coordinates of p in triangle (a, b, c) after projecting p onto its plane.
glm::dvec3 barycentric(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c);

// A small scene that exercises every term: a sphere on a plane, camera looking down at both.
scene::Scene small_scene(int width = 96, int height = 64);

}  // namespace test_support
