// glTF scenes rendered end to end: a file on its own, a binary file without camera or lights, and
// a scene file that references a glTF file and adds lights and fog (assets: tools/make_test_gltf.py).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "scene/scene_file.h"

namespace {

using test_support::compare_with_model;
using test_support::gpu;

class GltfRender : public test_support::GpuTest {};

const std::string assets = SHADELAB_TEST_SCENES "/../gltf/";

TEST_F(GltfRender, TexturedQuadMatchesTheModelAndForwardPhong) {
    scene::Scene s = scene::load_scene_file(assets + "textured_quad.gltf");
    s.width = 96;
    s.height = 72;
    ASSERT_EQ(s.objects.size(), 1u);
    ASSERT_EQ(s.textures.size(), 1u);
    ASSERT_EQ(s.point_lights.size(), 1u);
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame deferred = gpu().renderer->render(prepared, {render::Method::deferred});
    const test_support::Comparison c = compare_with_model(deferred, prepared);
    EXPECT_EQ(c.non_finite, 0);
    EXPECT_GT(c.covered_pixels, 96 * 72 / 5);
    EXPECT_LE(c.max_relative_error, 1e-4);

    // The checker texture reaches the G-buffer: red texels (no green) and white ones.
    float min_green = 1, max_green = 0;
    for (const glm::vec4& a : deferred.gbuffer.albedo) {
        if (a.a == 0) continue;
        min_green = std::min(min_green, a.g);
        max_green = std::max(max_green, a.g);
    }
    EXPECT_LT(min_green, 0.2f);
    EXPECT_GT(max_green, 0.8f);

    // Forward per-fragment Phong samples the same texture at the same coordinates.
    const render::Frame forward = gpu().renderer->render(prepared, {render::Method::forward_phong});
    double diff = 0, peak = 0;
    for (size_t i = 0; i < forward.color.size(); i += 4) {
        if (forward.color[i + 3] == 0 || deferred.color[i + 3] == 0) continue;
        for (int k = 0; k < 3; ++k) {
            peak = std::max(peak, double(deferred.color[i + k]));
            diff = std::max(diff, std::abs(double(forward.color[i + k]) - deferred.color[i + k]));
        }
    }
    std::printf("forward-phong vs deferred on the textured quad: %.3g of peak\n", diff / peak);
    EXPECT_LE(diff / peak, 1e-4);
}

TEST_F(GltfRender, BareBinaryFileGetsACameraAndLights) {
    scene::Scene s = scene::load_scene_file(assets + "bare_quad.glb");
    s.width = 64;
    s.height = 48;
    EXPECT_TRUE(s.point_lights.empty());
    EXPECT_FALSE(s.directional_lights.empty());  // the default key and fill lights
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame frame = gpu().renderer->render(prepared, {render::Method::deferred});
    const test_support::Comparison c = compare_with_model(frame, prepared);
    EXPECT_EQ(c.non_finite, 0);
    EXPECT_GT(c.covered_pixels, 64 * 48 / 10);  // the framing camera sees the quad
    EXPECT_GT(c.peak, 0.05);                    // and the default lights light it
    EXPECT_LE(c.max_relative_error, 1e-4);
}

TEST_F(GltfRender, SceneFileAddsLightsAndFogToAGltfFile) {
    const scene::Scene s = scene::load_scene_file(assets + "quad_with_lights.json");
    EXPECT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.point_lights.size(), 1u);  // from the glTF file; the generator adds 20 at render time
    EXPECT_TRUE(s.fog.enabled);
    const scene::PreparedScene prepared = scene::prepare(s);
    for (render::Method method : {render::Method::deferred, render::Method::gouraud}) {
        const render::Frame frame = gpu().renderer->render(prepared, {method});
        EXPECT_EQ(frame.light_count, 21);
        if (method == render::Method::deferred) {
            EXPECT_LE(compare_with_model(frame, prepared).max_relative_error, 1e-4);
        }
        for (float v : frame.color) ASSERT_TRUE(std::isfinite(v));
    }
}

TEST_F(GltfRender, BadGltfReferenceNamesTheSceneField) {
    const std::string text = R"({"gltf": "does-not-exist.gltf"})";
    try {
        scene::parse_scene_json(text, assets + "inline.json");
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("does-not-exist.gltf"), std::string::npos) << e.what();
    }
}

}  // namespace
