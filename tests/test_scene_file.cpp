// Scene-file parsing: defaults, every field, and a clear one-line error for each kind of bad input.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <string_view>

#include "scene/message_format.h"
#include "scene/scene_budget.h"
#include "scene/scene_file.h"
#include "shared.h"

namespace {

const std::string file = "scenes/bad.json";

// Parses `text` expecting a SceneError; returns its message ("" and a test failure if none).
std::string error_of(std::string_view text) {
    try {
        scene::parse_scene_json(text, file);
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected a SceneError for: " << text;
    return {};
}

// The message must be one line reading "FILE: WHERE: ..." and mention `problem`.
::testing::AssertionResult reports(std::string_view text, const std::string& where, const std::string& problem) {
    const std::string msg = error_of(text);
    const std::string prefix = file + ": " + where + ": ";
    if (msg.rfind(prefix, 0) != 0)
        return ::testing::AssertionFailure() << "message \"" << msg << "\" does not start with \"" << prefix << "\"";
    if (msg.find(problem) == std::string::npos)
        return ::testing::AssertionFailure() << "message \"" << msg << "\" does not mention \"" << problem << "\"";
    if (msg.find('\n') != std::string::npos)
        return ::testing::AssertionFailure() << "message \"" << msg << "\" is not one line";
    return ::testing::AssertionSuccess();
}

void expect_vec(const glm::dvec3& got, double x, double y, double z) {
    EXPECT_EQ(got.x, x);
    EXPECT_EQ(got.y, y);
    EXPECT_EQ(got.z, z);
}

}  // namespace

TEST(SceneFile, EmptyObjectGivesDefaults) {
    const scene::Scene s = scene::parse_scene_json("{}", "scenes/empty.json");
    const scene::Scene d;
    EXPECT_EQ(s.source, "scenes/empty.json");
    EXPECT_EQ(s.width, d.width);
    EXPECT_EQ(s.height, d.height);
    EXPECT_EQ(s.background, d.background);
    EXPECT_EQ(s.camera.position, d.camera.position);
    EXPECT_EQ(s.camera.target, d.camera.target);
    EXPECT_EQ(s.camera.up, d.camera.up);
    EXPECT_EQ(s.camera.fov_y_deg, d.camera.fov_y_deg);
    EXPECT_EQ(s.camera.near_plane, d.camera.near_plane);
    EXPECT_EQ(s.camera.far_plane, d.camera.far_plane);
    EXPECT_EQ(s.shading.specular, d.shading.specular);
    EXPECT_EQ(s.shading.alpha, d.shading.alpha);
    EXPECT_EQ(s.shading.beta, d.shading.beta);
    EXPECT_EQ(s.shading.gamma, d.shading.gamma);
    EXPECT_EQ(s.shading.ambient, d.shading.ambient);
    EXPECT_EQ(s.attenuation.model, d.attenuation.model);
    EXPECT_EQ(s.attenuation.kc, d.attenuation.kc);
    EXPECT_EQ(s.attenuation.kl, d.attenuation.kl);
    EXPECT_EQ(s.attenuation.kq, d.attenuation.kq);
    EXPECT_EQ(s.fog.enabled, d.fog.enabled);
    EXPECT_EQ(s.fog.start, d.fog.start);
    EXPECT_EQ(s.fog.end, d.fog.end);
    EXPECT_EQ(s.fog.color, d.fog.color);
    EXPECT_TRUE(s.objects.empty());
    EXPECT_TRUE(s.point_lights.empty());
    EXPECT_TRUE(s.directional_lights.empty());
    EXPECT_TRUE(s.light_generators.empty());
}

TEST(SceneFile, EmptySectionsAndElementsGiveDefaults) {
    const scene::Scene s = scene::parse_scene_json(
        R"({"image": {}, "camera": {}, "objects": [{"type": "plane", "material": {}}],
            "lights": [{"type": "point", "position": [1, 2, 3]}], "light_generators": [{}]})",
        "x.json");
    const scene::Object o;
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].size, o.size);
    EXPECT_EQ(s.objects[0].tessellation, o.tessellation);
    EXPECT_EQ(s.objects[0].material.albedo, o.material.albedo);
    EXPECT_EQ(s.objects[0].material.shininess, o.material.shininess);
    ASSERT_EQ(s.point_lights.size(), 1u);
    expect_vec(s.point_lights[0].color, 1, 1, 1);
    EXPECT_FALSE(s.point_lights[0].range.has_value());
    ASSERT_EQ(s.light_generators.size(), 1u);
    EXPECT_EQ(s.light_generators[0].count, 0);
    EXPECT_EQ(s.light_generators[0].seed, 1u);
}

TEST(SceneFile, FullSceneSetsEveryField) {
    const char* text = R"({
      "image": {"width": 320, "height": 2e2},
      "background": [0.25, 0.5, 0.75],
      "camera": {"position": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1],
                 "fov_y": 60, "near": 0.5, "far": 50},
      "shading": {"specular": "blinn-phong", "alpha": 0.5, "beta": 0.25, "gamma": 2,
                  "ambient": [0.1, 0.2, 0.3]},
      "attenuation": {"model": "polynomial", "kc": 0.5, "kl": 0.25, "kq": 0.125, "tree_error": 0.25,
                      "tree_min_lights": 0},
      "fog": {"enabled": true, "start": 5, "end": 5, "color": [0.5, 0.25, 0]},
      "objects": [
        {"name": "ball", "type": "sphere", "radius": 2, "tessellation": 3,
         "translation": [1, -2, 3], "rotation": [90, 45, -30], "scale": [1, 2, 0.5],
         "material": {"albedo": [1, 0.5, 0], "specular": [0, 0.25, 1], "shininess": 0}},
        {"name": "floor", "type": "plane", "size": 20, "tessellation": 1}
      ],
      "lights": [
        {"type": "point", "position": [0, 4, 0], "color": [0.5, 1, 2], "intensity": 2, "range": 7.5},
        {"type": "directional", "direction": [0, -3, 4], "color": [1, 0.5, 0.25], "intensity": 4}
      ],
      "light_generators": [
        {"count": 1000000, "seed": 18446744073709551615,
         "bounds": {"min": [-1, -2, -3], "max": [1, 2, 3]},
         "color_min": [0.5, 0.5, 0.5], "color_max": [0.5, 0.75, 1],
         "intensity_min": 0, "intensity_max": 3}
      ]
    })";
    const scene::Scene s = scene::parse_scene_json(text, "scenes/full.json");

    EXPECT_EQ(s.source, "scenes/full.json");
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    expect_vec(s.background, 0.25, 0.5, 0.75);

    expect_vec(s.camera.position, 1, 2, 3);
    expect_vec(s.camera.target, 0, 1, 0);
    expect_vec(s.camera.up, 0, 0, 1);
    EXPECT_EQ(s.camera.fov_y_deg, 60.0);
    EXPECT_EQ(s.camera.near_plane, 0.5);
    EXPECT_EQ(s.camera.far_plane, 50.0);

    EXPECT_EQ(s.shading.specular, scene::SpecularModel::blinn_phong);
    EXPECT_EQ(s.shading.alpha, 0.5);
    EXPECT_EQ(s.shading.beta, 0.25);
    EXPECT_EQ(s.shading.gamma, 2.0);
    expect_vec(s.shading.ambient, 0.1, 0.2, 0.3);

    EXPECT_EQ(s.attenuation.model, scene::AttenuationModel::polynomial);
    EXPECT_EQ(s.attenuation.kc, 0.5);
    EXPECT_EQ(s.attenuation.kl, 0.25);
    EXPECT_EQ(s.attenuation.kq, 0.125);
    EXPECT_EQ(s.tree_error, 0.25);
    EXPECT_EQ(s.tree_min_lights, 0);

    EXPECT_TRUE(s.fog.enabled);
    EXPECT_EQ(s.fog.start, 5.0);
    EXPECT_EQ(s.fog.end, 5.0);
    expect_vec(s.fog.color, 0.5, 0.25, 0);

    ASSERT_EQ(s.objects.size(), 2u);
    const scene::Object& ball = s.objects[0];
    EXPECT_EQ(ball.name, "ball");
    EXPECT_EQ(ball.kind, scene::MeshKind::sphere);
    EXPECT_EQ(ball.radius, 2.0);
    EXPECT_EQ(ball.tessellation, 3);
    expect_vec(ball.translation, 1, -2, 3);
    expect_vec(ball.rotation_deg, 90, 45, -30);
    expect_vec(ball.scale, 1, 2, 0.5);
    expect_vec(ball.material.albedo, 1, 0.5, 0);
    expect_vec(ball.material.specular, 0, 0.25, 1);
    EXPECT_EQ(ball.material.shininess, 0.0);
    const scene::Object& floor = s.objects[1];
    EXPECT_EQ(floor.name, "floor");
    EXPECT_EQ(floor.kind, scene::MeshKind::plane);
    EXPECT_EQ(floor.size, 20.0);
    EXPECT_EQ(floor.tessellation, 1);

    ASSERT_EQ(s.point_lights.size(), 1u);
    expect_vec(s.point_lights[0].position, 0, 4, 0);
    expect_vec(s.point_lights[0].color, 1, 2, 4);  // colour times intensity
    ASSERT_TRUE(s.point_lights[0].range.has_value());
    EXPECT_EQ(*s.point_lights[0].range, 7.5);

    ASSERT_EQ(s.directional_lights.size(), 1u);
    EXPECT_NEAR(s.directional_lights[0].direction.x, 0.0, 1e-15);  // stored normalized
    EXPECT_NEAR(s.directional_lights[0].direction.y, -0.6, 1e-15);
    EXPECT_NEAR(s.directional_lights[0].direction.z, 0.8, 1e-15);
    expect_vec(s.directional_lights[0].color, 4, 2, 1);

    ASSERT_EQ(s.light_generators.size(), 1u);
    const scene::LightGenerator& g = s.light_generators[0];
    EXPECT_EQ(g.count, 1000000);
    EXPECT_EQ(g.seed, 18446744073709551615u);
    expect_vec(g.bounds_min, -1, -2, -3);
    expect_vec(g.bounds_max, 1, 2, 3);
    expect_vec(g.color_min, 0.5, 0.5, 0.5);
    expect_vec(g.color_max, 0.5, 0.75, 1);
    EXPECT_EQ(g.intensity_min, 0.0);
    EXPECT_EQ(g.intensity_max, 3.0);
}

TEST(SceneFile, LoadsFromDisk) {
    const std::string path = ::testing::TempDir() + "shadelab_scene_file_test.json";
    {
        std::ofstream out(path, std::ios::binary);
        out << R"({"image": {"width": 8, "height": 4}})";
    }
    const scene::Scene s = scene::load_scene_file(path);
    std::remove(path.c_str());
    EXPECT_EQ(s.source, path);
    EXPECT_EQ(s.width, 8);
    EXPECT_EQ(s.height, 4);
}

// ---- bad input: one test per kind -----------------------------------------------------------------

TEST(SceneFileError, MalformedJsonGivesLineAndColumn) {
    // The '}' after the stray comma is on line 3, column 23.
    EXPECT_TRUE(reports("{\n  \"objects\": [\n    {\"type\": \"sphere\",}\n  ]\n}", "line 3, column 23", "unexpected '}'"));
    // A bad literal is reported where the parser gave up on it: the '}' after "tru".
    EXPECT_TRUE(reports("{\"image\": {\"width\": tru}}", "line 1, column 24", "invalid literal"));
    EXPECT_TRUE(reports("{\"image\":", "line 1, column 10", "unexpected end of input"));
}

TEST(SceneFileError, EmptyFile) {
    const std::string msg = error_of("");
    EXPECT_EQ(msg.rfind(file + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
    EXPECT_NE(error_of(" \n\t").find("empty"), std::string::npos);
}

TEST(SceneFileError, TopLevelMustBeObject) {
    const std::string msg = error_of("[1, 2, 3]");
    EXPECT_EQ(msg, file + ": the top level must be a JSON object (got array)");
}

TEST(SceneFileError, UnknownTopLevelKey) { EXPECT_TRUE(reports(R"({"objetcs": []})", "objetcs", "unknown key")); }

TEST(SceneFileError, UnknownNestedKey) {
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere"}, {"type": "plane", "material": {"shinyness": 4}}]})",
                        "objects[1].material.shinyness", "unknown key"));
    EXPECT_TRUE(reports(R"({"light_generators": [{"bounds": {"min": [0,0,0], "mx": [1,1,1]}}]})",
                        "light_generators[0].bounds.mx", "unknown key"));
}

TEST(SceneFileError, DuplicateKey) {
    EXPECT_TRUE(reports(R"({"fog": {"start": 1, "start": 2}})", "fog.start", "duplicate key"));
}

TEST(SceneFileError, WrongType) {
    EXPECT_TRUE(reports(R"({"fog": {"enabled": "yes"}})", "fog.enabled", "must be a boolean"));
    EXPECT_TRUE(reports(R"({"background": "black"})", "background", "must be an array of 3 numbers (got string)"));
    EXPECT_TRUE(reports(R"({"background": [0, 0]})", "background", "must be an array of 3 numbers"));
    EXPECT_TRUE(reports(R"({"camera": {"position": [0, "1", 0]}})", "camera.position[1]", "must be a number (got string)"));
    EXPECT_TRUE(reports(R"({"objects": {"type": "sphere"}})", "objects", "must be an array"));
    EXPECT_TRUE(reports(R"({"shading": []})", "shading", "must be an object"));
}

TEST(SceneFileError, NegativeShininess) {
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere"}, {"type": "sphere"},
                                        {"type": "sphere", "material": {"shininess": -1}}]})",
                        "objects[2].material.shininess", "must be in [0, 10000] (got -1)"));
}

TEST(SceneFileError, AlbedoOutOfRange) {
    EXPECT_TRUE(reports(R"({"objects": [{"type": "plane", "material": {"albedo": [0.5, 1.5, 0]}}]})",
                        "objects[0].material.albedo[1]", "must be in [0, 1] (got 1.5)"));
}

TEST(SceneFileError, FogEndBeforeStart) {
    EXPECT_TRUE(reports(R"({"fog": {"start": 20, "end": 10}})", "fog.end", "must be >= start"));
}

TEST(SceneFileError, ZeroSizeImage) {
    EXPECT_TRUE(reports(R"({"image": {"width": 0}})", "image.width", "[1, 16384] (got 0)"));
    EXPECT_TRUE(reports(R"({"image": {"height": 16385}})", "image.height", "[1, 16384]"));
}

TEST(SceneFileError, NonIntegerWidth) {
    EXPECT_TRUE(reports(R"({"image": {"width": 3.5}})", "image.width", "must be an integer (got 3.5)"));
}

TEST(SceneFileError, TreeMinLightsIsACount) {
    EXPECT_TRUE(reports(R"({"attenuation": {"tree_min_lights": -1}})", "attenuation.tree_min_lights", "-1"));
    EXPECT_TRUE(reports(R"({"attenuation": {"tree_min_lights": 2.5}})", "attenuation.tree_min_lights",
                        "must be an integer (got 2.5)"));
}

TEST(SceneFileError, InfiniteNumber) {
    EXPECT_TRUE(
        reports(R"({"objects": [{"type": "sphere", "radius": 1e999}]})", "objects[0].radius", "must be a finite number"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, -1e400, 0]}]})", "lights[0].position[1]",
                        "must be a finite number"));
}

TEST(SceneFileError, MissingRequiredType) {
    EXPECT_TRUE(reports(R"({"objects": [{"radius": 2}]})", "objects[0].type", "is required"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0,0,0]}, {"color": [1,1,1]}]})", "lights[1].type",
                        "is required"));
}

TEST(SceneFileError, MissingLightPlacement) {
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point"}]})", "lights[0].position", "is required"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "directional"}]})", "lights[0].direction", "is required"));
}

TEST(SceneFileError, BadEnumString) {
    EXPECT_TRUE(reports(R"({"shading": {"specular": "blinn"}})", "shading.specular",
                        R"(must be one of "phong", "blinn-phong" (got "blinn"))"));
    EXPECT_TRUE(reports(R"({"attenuation": {"model": "linear"}})", "attenuation.model", "must be one of"));
    EXPECT_TRUE(reports(R"({"objects": [{"type": "cube"}]})", "objects[0].type", "must be one of"));
}

TEST(SceneFileError, ZeroDirection) {
    EXPECT_TRUE(reports(R"({"lights": [{"type": "directional", "direction": [0, 0, 0]}]})", "lights[0].direction",
                        "must be non-zero"));
}

TEST(SceneFileError, KeyForTheOtherKind) {
    EXPECT_TRUE(reports(R"({"objects": [{"type": "plane", "radius": 1}]})", "objects[0].radius", "only spheres"));
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere", "size": 1}]})", "objects[0].size", "only planes"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "directional", "direction": [0,-1,0], "range": 2}]})", "lights[0].range",
                        "only point lights"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0,1,0], "direction": [0,-1,0]}]})",
                        "lights[0].direction", "only directional lights"));
}

TEST(SceneFileError, TessellationRange) {
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere", "tessellation": 2}]})", "objects[0].tessellation", "[3, 4096]"));
    EXPECT_TRUE(reports(R"({"objects": [{"type": "plane", "tessellation": 0}]})", "objects[0].tessellation", "[1, 4096]"));
}

TEST(SceneFileError, BadCamera) {
    EXPECT_TRUE(reports(R"({"camera": {"fov_y": 180}})", "camera.fov_y", "must be in (0, 180)"));
    EXPECT_TRUE(reports(R"({"camera": {"near": 10, "far": 5}})", "camera.far", "must be > near"));
    EXPECT_TRUE(reports(R"({"camera": {"position": [1, 1, 1], "target": [1, 1, 1]}})", "camera.target",
                        "must differ from position"));
    EXPECT_TRUE(reports(R"({"camera": {"position": [0, 5, 0], "target": [0, 0, 0]}})", "camera.up", "parallel"));
}

TEST(SceneFileError, PolynomialNeedsPositiveKc) {
    EXPECT_TRUE(reports(R"({"attenuation": {"model": "polynomial", "kc": 0}})", "attenuation.kc", "must be >= 1e-06"));
    // The same coefficients are fine when the polynomial model is not used.
    EXPECT_NO_THROW(scene::parse_scene_json(R"({"attenuation": {"model": "none", "kc": 0}})", file));
}

TEST(SceneFileError, ValuesThatOverflowFloatOnTheGpu) {
    // Finite in double, but inf or NaN once the GPU has them in float.
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere", "material": {"shininess": 1e39}}]})",
                        "objects[0].material.shininess", "in [0, 10000]"));
    EXPECT_TRUE(reports(R"({"attenuation": {"model": "polynomial", "kc": 1e-300}})", "attenuation.kc", "1e-06"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, 1, 0], "intensity": 1e39}]})",
                        "lights[0].intensity", "1e+12"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, 1, 0], "color": [1e7, 1, 1], "intensity": 1e7}]})",
                        "lights[0].intensity", "1e+12"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, 1e39, 0]}]})", "lights[0].position[1]", "1e+09"));
    EXPECT_TRUE(reports(R"({"objects": [{"type": "sphere", "radius": 1e300}]})", "objects[0].radius", "1e+09"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, 1, 0], "range": 1e-39}]})", "lights[0].range",
                        ">= 1e-04"));
}

TEST(SceneFileError, GeneratorMinAboveMax) {
    EXPECT_TRUE(reports(R"({"light_generators": [{"bounds": {"min": [0, 4, 0]}}]})", "light_generators[0].bounds.max",
                        "must be >= min"));
    EXPECT_TRUE(reports(R"({"light_generators": [{"intensity_min": 2, "intensity_max": 1}]})",
                        "light_generators[0].intensity_max", "must be >= intensity_min"));
    EXPECT_TRUE(reports(R"({"light_generators": [{"count": -1}]})", "light_generators[0].count", "[0, 1000000]"));
}

TEST(SceneFileError, MissingFile) {
    const std::string path = "/nonexistent/shadelab/missing.json";
    try {
        scene::load_scene_file(path);
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
        EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
    }
}

TEST(SceneFileError, DirectoryIsNotAFile) {
    const std::string dir = ::testing::TempDir();
    try {
        scene::load_scene_file(dir);
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
    }
}

// ---- bounded resources --------------------------------------------------------------------------

TEST(SceneFileError, GeneratedLightsAreCappedInTotal) {
    std::string text = R"({"light_generators": [)";
    for (int i = 0; i < 10; ++i) text += std::string(i ? ", " : "") + R"({"count": 1000000})";
    text += "]}";
    EXPECT_TRUE(reports(text, "light_generators[1].count", "add up to 2000000, more than the 1000000"));
}

TEST(SceneFile, AreaLightsAndOrientedPointLights) {
    const scene::Scene s = scene::parse_scene_json(R"({"area_lights": [
        {"type": "quad", "center": [0, 3, 0], "u": [2, 0, 0], "v": [0, 0, 1], "color": [1, 0.5, 0.25], "intensity": 4,
         "samples": 100, "seed": 7},
        {"type": "disc", "center": [1, 2, 0], "normal": [0, -2, 0], "radius": 0.5, "power": 10},
        {"type": "sphere", "center": [0, 1, 0], "radius": 0.2}],
        "lights": [{"type": "point", "position": [0, 1, 0], "normal": [0, 0, 3]}]})",
                                                   file);
    ASSERT_EQ(s.area_lights.size(), 3u);
    const scene::AreaLight& quad = s.area_lights[0];
    EXPECT_EQ(quad.shape, scene::AreaShape::quad);
    EXPECT_EQ(quad.samples, 100);
    EXPECT_EQ(quad.seed, 7u);
    EXPECT_EQ(quad.radiance, glm::dvec3(4.0, 2.0, 1.0));
    EXPECT_EQ(quad.normal, glm::dvec3(0.0, -1.0, 0.0)) << "unit(u x v)";
    const scene::AreaLight& disc = s.area_lights[1];
    EXPECT_EQ(disc.normal, glm::dvec3(0.0, -1.0, 0.0));
    // Power: a one-sided Lambertian emitter sends pi L_e A.
    EXPECT_NEAR(disc.radiance.x, 10.0 / (3.141592653589793 * 3.141592653589793 * 0.25), 1e-12);
    EXPECT_EQ(s.area_lights[2].samples, 64) << "the default";
    ASSERT_EQ(s.point_lights.size(), 1u);
    ASSERT_TRUE(s.point_lights[0].normal.has_value());
    EXPECT_NEAR(glm::length(*s.point_lights[0].normal - glm::dvec3(0, 0, 1)), 0.0, 2e-4) << "quantised";
}

TEST(SceneFileError, BadAreaLights) {
    const auto one = [](const std::string& light) { return R"({"area_lights": [)" + light + "]}"; };
    EXPECT_TRUE(reports(one(R"({"type": "quad", "center": [0, 0, 0], "u": [1, 0, 0], "v": [2, 0, 0]})"), "area_lights[0].v",
                        "is parallel to u or zero"));
    EXPECT_TRUE(reports(one(R"({"type": "quad", "center": [0, 0, 0], "u": [0, 0, 0], "v": [0, 0, 1]})"), "area_lights[0].v",
                        "the quad has no area"));
    EXPECT_TRUE(reports(one(R"({"type": "disc", "center": [0, 0, 0], "radius": 1, "normal": [0, 0, 0]})"),
                        "area_lights[0].normal", "must be non-zero"));
    EXPECT_TRUE(
        reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 0})"), "area_lights[0].radius", "(0, 1e+09]"));
    EXPECT_TRUE(reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "samples": 0})"),
                        "area_lights[0].samples", "[1, 1000000]"));
    EXPECT_TRUE(reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "intensity": 1, "power": 2})"),
                        "area_lights[0].power", "not both"));
    EXPECT_TRUE(reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "u": [1, 0, 0]})"), "area_lights[0].u",
                        "only quads"));
    EXPECT_TRUE(reports(one(R"({"type": "quad", "center": [0, 0, 0], "radius": 1})"), "area_lights[0].radius",
                        "only discs and spheres"));
    EXPECT_TRUE(reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1, "intensity": 1e999})"),
                        "area_lights[0].intensity", "finite"));
    EXPECT_TRUE(reports(one(R"({"type": "sphere", "center": [0, 0, 0], "radius": 1000, "intensity": 1e9})"),
                        "area_lights[0].intensity", "L_e x area must be <= 1e+12"));
    EXPECT_TRUE(reports(one(R"({"type": "hexagon", "center": [0, 0, 0]})"), "area_lights[0].type", "must be one of"));
    EXPECT_TRUE(reports(one(R"({"type": "triangle", "center": [0, 0, 0]})"), "area_lights[0].center",
                        "a triangle has vertices, not a center"));
    EXPECT_TRUE(reports(one(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 1, 1], [2, 2, 2]]})"),
                        "area_lights[0].vertices", "in a line"));
    EXPECT_TRUE(reports(one(R"({"type": "triangle", "vertices": [[0, 0, 0], [1, 1, 1]]})"), "area_lights[0].vertices",
                        "must be 3 corners"));
    EXPECT_TRUE(reports(R"({"gltf_area_lights": 10})", "gltf_area_lights", "needs a gltf file"));
    EXPECT_TRUE(reports(R"({"light_generators": [{"count": 999999}], "area_lights": [
        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "samples": 2}]})",
                        "area_lights[0].samples", "more than the 1000000 generated lights"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "point", "position": [0, 0, 0], "normal": [0, 0, 0]}]})",
                        "lights[0].normal", "must be non-zero"));
    EXPECT_TRUE(reports(R"({"lights": [{"type": "directional", "direction": [0, -1, 0], "normal": [0, 0, 1]}]})",
                        "lights[0].normal", "only point lights"));
}

TEST(SceneFileError, EndlessFileFailsFast) {
    try {
        scene::load_scene_file("/dev/zero");
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(std::string(e.what()), "/dev/zero: is larger than the 64 MiB a scene file may have");
    }
}

TEST(SceneFile, NearPlaneThatDropsTheSceneWarns) {
    const scene::Scene s = scene::parse_scene_json(R"({"camera": {"near": 1e-7, "far": 100}})", file);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0],
              file +
                  ": camera.near: near 1e-07 with far 100 draws nothing beyond about 3.36 from the camera "
                  "(the float depth buffer rounds it to the far plane); a near of at least 2.98e-06 avoids it");
    EXPECT_TRUE(scene::parse_scene_json(R"({"camera": {"near": 0.01, "far": 1000}})", file).warnings.empty());
}

TEST(SceneBudget, ImageSizeHasOneLimitForFileAndFlag) {
    EXPECT_NO_THROW(scene::check_image_size(4096, 4096, "--size"));
    EXPECT_NO_THROW(scene::check_image_size(16384, 1024, "--size"));
    try {
        scene::check_image_size(8192, 4096, "--size");
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "--size: 8192x4096 is 33554432 pixels, more than the 16777216 (4096x4096) an image may have");
    }
    try {
        scene::check_image_size(16385, 1, "a.json: image");
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        EXPECT_EQ(std::string(e.what()), "a.json: image: 16385x1 is not in 1 ... 16384 per edge");
    }
}

TEST(SceneBudget, TwentyFineSpheresAreRefusedNamingTheField) {
    std::string text = R"({"objects": [)";
    for (int i = 0; i < 20; ++i) text += std::string(i ? ", " : "") + R"({"type": "sphere", "tessellation": 4096})";
    text += "]}";
    const scene::Scene s = scene::parse_scene_json(text, file);
    const scene::MemoryBudget budget{8ull << 30, "--max-memory 8G"};
    try {
        scene::check_scene_budget(s, budget, true, file + ": image");
        FAIL() << "expected a SceneError";
    } catch (const scene::SceneError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file + ": objects[0].tessellation: the render needs about ", 0), 0u) << msg;
        EXPECT_NE(
            msg.find(
                "more than the memory budget of 8 GiB (--max-memory 8G); the largest part: 20 objects, 167895060 vertices"),
            std::string::npos)
            << msg;
    }
    // The same scene at tessellation 32 fits easily.
    std::string small = text;
    for (std::size_t at; (at = small.find("4096")) != std::string::npos;) small.replace(at, 4, "32");
    EXPECT_NO_THROW(scene::check_scene_budget(scene::parse_scene_json(small, file), budget, true, file + ": image"));
}

TEST(SceneBudget, EstimateCountsGeneratedLightsAndTheListPool) {
    const scene::Scene s = scene::parse_scene_json(R"({"image": {"width": 4096, "height": 4096},
                                                "light_generators": [{"count": 1000000}]})",
                                                   file);
    const auto needs = scene::estimate_memory(s, true, "--size");
    ASSERT_EQ(needs.size(), 5u);
    EXPECT_EQ(needs[0].field, file + ": light_generators");
    EXPECT_EQ(needs[0].what, "1000000 lights");
    EXPECT_EQ(needs[3].bytes, 4096ull * 4096 * 256);  // the image and its copies
    EXPECT_EQ(needs[4].bytes,
              512ull * 512 * CUT_POOL_PER_TILE * 32);  // deferred-tree's entries per 8x8 tile, 32 bytes each
    EXPECT_EQ(scene::estimate_memory(s, false, "--size").size(), 4u);  // no lists without the tiled method
}

TEST(SceneBudget, DefaultBudgetIsHalfTheAvailableMemory) {
    const scene::MemoryBudget b = scene::default_memory_budget();
    EXPECT_GT(b.bytes, 0u);
    EXPECT_LT(b.bytes, std::numeric_limits<std::uint64_t>::max());
    EXPECT_EQ(b.origin, "half the memory available; --max-memory sets it");
}

TEST(MessageFormat, NumbersReadAsGiven) {
    EXPECT_EQ(scene::format_number(1e30), "1e+30");
    EXPECT_EQ(scene::format_number(0.1), "0.1");
    EXPECT_EQ(scene::format_number(-0.0), "-0");
    EXPECT_EQ(scene::format_number(1e-6), "1e-06");
    EXPECT_EQ(scene::format_bytes(512ull << 20), "512 MiB");
    EXPECT_EQ(scene::format_bytes(5ull << 29), "2.5 GiB");
    EXPECT_EQ(scene::format_bytes(1000 << 10), "1000 KiB");
}

TEST(MessageFormat, RawBytesAreEscaped) {
    EXPECT_EQ(scene::printable("a\x01"
                               "b\nc"),
              "a\\x01b\\x0Ac");
    EXPECT_EQ(scene::printable("\xff\xfe"), "\\xFF\\xFE");                  // not UTF-8
    EXPECT_EQ(scene::printable("\xc3\xa9t\xc3\xa9"), "\xc3\xa9t\xc3\xa9");  // valid UTF-8 is kept
    EXPECT_EQ(scene::printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");         // a UTF-16 surrogate is not UTF-8
    EXPECT_EQ(scene::printable("\xc2\x85"), "\\xC2\\x85");                  // U+0085, a C1 control
}
