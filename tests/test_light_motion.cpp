// Lights that move: a generator's motion (scene/lights.h), the scene's time in scene files and in
// scene.json, and a renderer whose lights move every frame, against still renders of each instant.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "gpu_test_support.h"
#include "render/reports.h"
#include "scene/lights.h"
#include "scene/scene_file.h"

namespace {

scene::LightGenerator moving_generator(scene::MotionKind kind, double speed) {
    scene::LightGenerator g;
    g.count = 400;
    g.seed = 99;
    g.bounds_min = {-2.0, 0.5, -1.0};
    g.bounds_max = {3.0, 1.5, 2.0};
    g.motion = {kind, speed};
    return g;
}

// Catches: velocities drawn from the lights' own stream (every colour and start would change with
// the motion), a motion applied at time 0, a motion that moves no light.
TEST(LightMotion, ColoursAndStartsDoNotDependOnTheMotion) {
    const std::vector<scene::PointLight> still = scene::generate_lights(moving_generator(scene::MotionKind::none, 0.0));
    for (scene::MotionKind kind : {scene::MotionKind::drift, scene::MotionKind::orbit}) {
        const scene::LightGenerator g = moving_generator(kind, 0.7);
        const std::vector<scene::PointLight> at_0 = scene::generate_lights(g, 0.0);
        const std::vector<scene::PointLight> at_2 = scene::generate_lights(g, 2.0);
        ASSERT_EQ(at_0.size(), still.size());
        int moved = 0;
        for (size_t i = 0; i < still.size(); ++i) {
            EXPECT_EQ(at_0[i].position, still[i].position) << i;
            EXPECT_EQ(at_0[i].color, still[i].color) << i;
            EXPECT_EQ(at_2[i].color, still[i].color) << i;
            moved += at_2[i].position != still[i].position;
        }
        EXPECT_GT(moved, 390);
    }
    EXPECT_EQ(scene::generate_lights(moving_generator(scene::MotionKind::none, 5.0), 3.0)[17].position, still[17].position);
}

// A drifting light stays in its bounds, moves no faster than the generator's speed, and its speeds
// fill [0, speed): its path is a straight line until it meets a face, then reflected.
// Catches: no reflection (lights leave the box), a reflection that jumps (a sawtooth instead of a
// triangle wave), speeds not scaled by the generator's.
TEST(LightMotion, DriftStaysInItsBoundsAtItsSpeed) {
    const double speed = 0.9, dt = 0.01;
    const scene::LightGenerator g = moving_generator(scene::MotionKind::drift, speed);
    std::vector<scene::PointLight> before = scene::generate_lights(g, 0.0);
    double fastest = 0;
    for (int step = 1; step <= 600; ++step) {  // 6 s: most lights meet a face, some several
        const std::vector<scene::PointLight> now = scene::generate_lights(g, step * dt);
        for (size_t i = 0; i < now.size(); ++i) {
            const glm::dvec3 p = now[i].position;
            ASSERT_TRUE(glm::all(glm::greaterThanEqual(p, g.bounds_min)) && glm::all(glm::lessThanEqual(p, g.bounds_max)))
                << i << " at t = " << step * dt;
            const double v = glm::length(p - before[i].position) / dt;
            ASSERT_LE(v, speed * (1 + 1e-9)) << i << " at t = " << step * dt;
            fastest = std::max(fastest, v);
        }
        before = now;
    }
    EXPECT_GT(fastest, 0.97 * speed);
}

// Catches: an orbit about another axis (the height or the radius would change), one angle for
// every light (all in step), an angle not divided by the radius (speeds beyond the generator's).
TEST(LightMotion, OrbitKeepsHeightAndRadiusAtItsSpeed) {
    const double speed = 1.3, t = 0.05;
    const scene::LightGenerator g = moving_generator(scene::MotionKind::orbit, speed);
    const glm::dvec2 centre(0.5, 0.5);  // the bounds' centre in x and z
    const std::vector<scene::PointLight> a = scene::generate_lights(g, 0.0), b = scene::generate_lights(g, t);
    int clockwise = 0;
    double fastest = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        const glm::dvec3 p = a[i].position, q = b[i].position;
        EXPECT_EQ(q.y, p.y) << i;
        const glm::dvec2 arm_p = glm::dvec2(p.x, p.z) - centre, arm_q = glm::dvec2(q.x, q.z) - centre;
        EXPECT_NEAR(glm::length(arm_q), glm::length(arm_p), 1e-12) << i;
        const double v = glm::length(q - p) / t;  // a chord: at most the speed along the arc
        EXPECT_LE(v, speed * (1 + 1e-9)) << i;
        fastest = std::max(fastest, v);
        clockwise += arm_p.x * arm_q.y - arm_p.y * arm_q.x < 0;
    }
    EXPECT_GT(fastest, 0.95 * speed);
    EXPECT_GT(clockwise, 150);  // either way round, about half each
    EXPECT_LT(clockwise, 250);
}

// A render's scene.json records the time and each generator's motion; read back, the scene
// prepares to the same lights bit for bit. Catches: the time or the motion not written (the lights
// would come back where they start), the time not applied when the file is read.
TEST(LightMotion, TimeAndMotionInSceneJsonRemakeTheLightsBitForBit) {
    scene::Scene s;
    s.light_generators = {moving_generator(scene::MotionKind::drift, 0.4), moving_generator(scene::MotionKind::orbit, 2.0)};
    s.light_generators[1].seed = 5;
    s.time = 7.25;
    const scene::PreparedScene prepared = scene::prepare(s);
    const nlohmann::json report = render::scene_report(prepared);
    EXPECT_EQ(report["time"].get<double>(), 7.25);
    EXPECT_EQ(report["light_generators"][1]["motion"]["type"], "orbit");
    const scene::PreparedScene again = scene::prepare(scene::parse_scene_json(report.dump(), "<scene.json>"));
    const std::vector<scene::PointLight>& a = prepared.scene().point_lights;
    const std::vector<scene::PointLight>& b = again.scene().point_lights;
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].position, b[i].position) << i;
    s.time = 0;
    EXPECT_NE(scene::prepare(s).scene().point_lights[3].position, a[3].position);
}

std::string motion_file_error(const std::string& text) {
    try {
        scene::parse_scene_json(text, "moving.json");
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    return "no error";
}

TEST(LightMotion, BadMotionOrTimeIsOneLineNamingTheField) {
    const auto has = [](const std::string& message, const std::string& part) {
        return message.find(part) != std::string::npos && message.find('\n') == std::string::npos;
    };
    EXPECT_TRUE(has(motion_file_error(R"({"light_generators": [{"motion": {"type": "spin"}}]})"),
                    "light_generators[0].motion.type"));
    EXPECT_TRUE(
        has(motion_file_error(R"({"light_generators": [{"motion": {"speed": 1}}]})"), "light_generators[0].motion"));
    EXPECT_TRUE(has(motion_file_error(R"({"light_generators": [{"motion": {"type": "drift", "speed": -1}}]})"),
                    "light_generators[0].motion.speed"));
    EXPECT_TRUE(has(motion_file_error(R"({"light_generators": [{"motion": {"type": "drift", "spin": 1}}]})"), "spin"));
    EXPECT_TRUE(has(motion_file_error(R"({"time": 1e12})"), "time"));
    EXPECT_TRUE(has(motion_file_error(R"({"time": "now"})"), "time"));
}

// A floor under moving lights, with a sphere: frame k of an animation is the still render of
// instant k, bit for bit, for a method with a light tree and for one without.
scene::Scene moving_scene(scene::MotionKind kind) {
    scene::Scene s = test_support::small_scene(64, 48);
    s.attenuation.cutoff = 0.0;
    s.point_lights.clear();
    scene::LightGenerator g = moving_generator(kind, 1.5);
    g.count = 600;
    g.intensity_max = 0.5;
    s.light_generators = {g};
    s.tree_min_lights = 0;  // deferred-tree cuts its 600 lights, not every light
    return s;
}

class LightMotionGpu : public test_support::GpuTest {};

// For deferred-naive, and for deferred-tree where the device cannot refit its tree on the GPU (the
// host then rebuilds it each frame). Catches: a frame shaded with the previous frame's lights or
// tree.
TEST_F(LightMotionGpu, EachFrameOfAnAnimationIsTheStillRenderOfItsInstant) {
    const std::vector<double> times = {0.0, 0.4, 1.1};
    const bool gpu_refits = test_support::gpu().ctx->float64;
    for (scene::MotionKind kind : {scene::MotionKind::drift, scene::MotionKind::orbit})
        for (render::Method method : {render::Method::deferred_tree, render::Method::deferred_naive}) {
            SCOPED_TRACE(render::method_name(method) + (kind == scene::MotionKind::drift ? ", drift" : ", orbit"));
            const scene::Scene s = moving_scene(kind);
            const auto at = [&](double t) {
                scene::Scene moved = s;
                moved.time = t;
                return scene::prepare(moved);
            };
            render::RenderOptions options{method, int(times.size()), true, 1};
            int asked = 0;
            options.frame_scene = [&](int k) {
                ++asked;
                return at(times[size_t(k)]);
            };
            const render::Frame animated = test_support::gpu().renderer->render(at(times[0]), options);
            EXPECT_EQ(asked, int(times.size()));
            const render::Frame last = test_support::render_with(at(times.back()), method);
            const render::Frame first = test_support::render_with(at(times[0]), method);
            ASSERT_EQ(animated.color.size(), last.color.size());
            EXPECT_FALSE(animated.color == first.color);  // the lights did move
            if (method == render::Method::deferred_tree && gpu_refits) {
                // The tree refitted over the first instant's topology, not the still render's: within
                // its bound of the exact image (LightTree.FramesOfMovingLightsWithTheRefittedTreeHoldTheirBound).
                EXPECT_EQ(animated.light_tree_host_build.min_ms, animated.light_tree_host_build.max_ms);
                EXPECT_GT(animated.light_tree_host_build.min_ms, 0.0);
            } else {
                EXPECT_TRUE(animated.color == last.color);
                EXPECT_TRUE(animated.error_bound == last.error_bound);
            }
            // The still render is the model's, within the GPU's tolerance.
            const test_support::Comparison c = test_support::compare_with_model(last, at(times.back()));
            EXPECT_EQ(c.non_finite, 0);
            if (method == render::Method::deferred_naive) {
                EXPECT_LE(c.max_relative_error, test_support::lighting_tolerance(s));
            }
        }
}

}  // namespace
