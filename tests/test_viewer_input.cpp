// The viewer's input without a window: the camera controller's motions checked from first
// principles (hand-computed positions), keys and edits as the settings they change
// (viewer/view_settings.h), the script parser's errors (file and line named), and the limits a
// resize and a flight meet (viewer/view_limits.h).
#include <algorithm>
#include <cmath>
#include <numbers>

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "render/method.h"
#include "scene/default_scene.h"
#include "scene/scene_budget.h"
#include "shared.h"
#include "viewer/camera_controller.h"
#include "viewer/keys.h"
#include "viewer/script.h"
#include "viewer/view_limits.h"
#include "viewer/view_settings.h"

namespace {

scene::Camera camera_at(glm::dvec3 position, glm::dvec3 target) {
    scene::Camera c;
    c.position = position;
    c.target = target;
    c.fov_y_deg = 90.0;  // tan(45 degrees) = 1: a pan of h/2 pixels moves the target by the distance
    return c;
}

void expect_near(glm::dvec3 a, glm::dvec3 b, double tolerance = 1e-12) {
    EXPECT_NEAR(a.x, b.x, tolerance);
    EXPECT_NEAR(a.y, b.y, tolerance);
    EXPECT_NEAR(a.z, b.z, tolerance);
}

// Catches: a reset that does not give back the scene's camera exactly (the R key, and the first
// frame, which must equal `render`).
TEST(CameraController, ResetIsTheScenesCamera) {
    const scene::Camera c = camera_at({1.0, 2.0, 7.0}, {0.5, 0.25, -1.0});
    const viewer::CameraController controller(c);
    expect_near(controller.apply(c).position, c.position);
    expect_near(controller.apply(c).target, c.target);
}

// Catches: a wrong sign or scale of the orbit: a drag of half the window's height to the left turns
// the eye by +90 degrees about +y, (x, y, z) -> (z, y, -x) around the target.
TEST(CameraController, OrbitQuarterTurn) {
    const scene::Camera c = camera_at({0.0, 3.0, 4.0}, {0.0, 0.0, 0.0});
    viewer::CameraController controller(c);
    controller.orbit(-50.0, 0.0, 100);
    expect_near(controller.apply(c).position, {4.0, 3.0, 0.0});
    // Pitch stops short of the pole: the up vector never lines up with the view.
    controller.orbit(0.0, 1e6, 100);
    const glm::dvec3 d = glm::normalize(controller.apply(c).position - c.target);
    EXPECT_LT(d.y, std::sin(89.5 * std::numbers::pi / 180.0));
}

// Catches: a pan that does not keep the point under the cursor there: with a 90-degree field of
// view, half the window's height is `distance` units at the target.
TEST(CameraController, PanMovesTheTargetWithTheCursor) {
    const scene::Camera c = camera_at({0.0, 0.0, 10.0}, {0.0, 0.0, 0.0});
    viewer::CameraController controller(c);
    controller.pan(50.0, 0.0, 100);  // cursor right: the scene follows it, the target moves left
    expect_near(controller.apply(c).target, {-10.0, 0.0, 0.0});
    expect_near(controller.apply(c).position, {-10.0, 0.0, 10.0});
}

// Catches: a vertical pan that moves the target the wrong way: a drag down (GLFW's y grows down)
// takes the scene down with the cursor, so the target moves up by the same units.
TEST(CameraController, VerticalPanMovesTheTargetAgainstTheCursor) {
    const scene::Camera c = camera_at({0.0, 0.0, 10.0}, {0.0, 0.0, 0.0});
    viewer::CameraController controller(c);
    controller.pan(0.0, 50.0, 100);
    expect_near(controller.apply(c).target, {0.0, 10.0, 0.0});
    expect_near(controller.apply(c).position, {0.0, 10.0, 10.0});
}

bool all_finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
double largest(glm::dvec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

// Catches: a camera that a NaN, an infinity or a huge motion takes where a scene file cannot
// follow (a screenshot's scene.json must load again): non-finite motions are ignored, the target
// stays within max_target_coordinate and the eye within the scene file's 1e9.
TEST(CameraController, EveryMotionKeepsTheCameraAScene) {
    const scene::Camera c = camera_at({0.0, 0.0, 10.0}, {0.0, 0.0, 0.0});
    viewer::CameraController controller(c);
    const double nan = std::nan(""), inf = INFINITY;
    controller.pan(nan, 0.0, 100);
    controller.orbit(0.0, inf, 100);
    controller.dolly(nan);
    controller.look(inf, 1.0, 100);
    controller.fly({nan, 0.0, 0.0}, 1.0);
    expect_near(controller.apply(c).position, c.position);  // none of them moved it
    controller.dolly(-1e6);                                 // as far as the distance goes
    for (int k = 0; k < 20; ++k) {
        controller.pan(1e5, -1e5, 36);
        controller.orbit(1e5, 3e4, 36);
    }
    const scene::Camera moved = controller.apply(c);
    ASSERT_TRUE(all_finite(moved.position) && all_finite(moved.target)) << moved.position.x;
    EXPECT_LE(largest(moved.target), viewer::max_target_coordinate);
    EXPECT_LT(largest(moved.position), 1e9);
    EXPECT_GT(glm::length(moved.position - moved.target), 0.0);
}

// Catches: dolly steps that are not multiplicative, and fly moves that depend on the frame rate.
TEST(CameraController, DollyAndFly) {
    const scene::Camera c = camera_at({0.0, 0.0, 10.0}, {0.0, 0.0, 0.0});
    viewer::CameraController controller(c);
    controller.dolly(1.0);
    expect_near(controller.apply(c).position, {0.0, 0.0, 8.5});
    controller.set_flying(true);
    const double speed = controller.fly_speed();
    viewer::CameraController halves = controller;
    controller.fly({0.0, 0.0, 1.0}, 1.0);  // forward for a second, in one frame
    halves.fly({0.0, 0.0, 1.0}, 0.5);      // or in two
    halves.fly({0.0, 0.0, 1.0}, 0.5);
    expect_near(controller.apply(c).position, {0.0, 0.0, 8.5 - speed}, 1e-9);
    expect_near(halves.apply(c).position, controller.apply(c).position, 1e-9);
}

// Catches: events applied out of frame order, or a field read into the wrong place.
int code_of(const char* name) { return *viewer::key_code(name); }

int binding_key(viewer::KeyAction action) {
    for (const viewer::KeyBinding& b : viewer::key_bindings())
        if (b.action == action) return b.key;
    ADD_FAILURE() << "no key for an action";
    return -1;
}

viewer::ViewSettings default_settings(render::Method method, int view) {
    viewer::ViewerOptions o;
    o.scene = scene::default_scene();
    o.method = method;
    o.view = view;
    return viewer::ViewSettings(o);
}

// Catches: a method key that keeps a view the new method lacks (deferred-tree's error bound
// under deferred), a key that changes a setting but says nothing is stale (the views or the
// scene not remade), the camera's keys taken as settings.
TEST(ViewSettings, KeysChangeTheSettingAndSayWhatIsStale) {
    using viewer::Change;
    viewer::ViewSettings s = default_settings(render::Method::deferred_tree, VIEW_ERROR_BOUND);
    std::string message;
    const render::MethodInfo& deferred = *std::find_if(render::methods().begin(), render::methods().end(),
                                                       [](const auto& m) { return m.method == render::Method::deferred; });
    EXPECT_EQ(s.apply_key(deferred.viewer_key, false, message), Change::views);
    EXPECT_EQ(s.method, render::Method::deferred);
    EXPECT_EQ(s.view, VIEW_LIT);

    const int lights = s.light_count;  // the default scene's generated lights
    ASSERT_GT(lights, 0);
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::more_lights), false, message), Change::scene);
    EXPECT_EQ(s.light_count, 2 * lights);
    EXPECT_TRUE(s.lights_changed);
    size_t generated = 0;
    for (const scene::LightGenerator& g : s.budget_scene().light_generators) generated += size_t(g.count);
    EXPECT_EQ(generated, size_t(2 * lights));
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::fewer_lights), false, message), Change::scene);
    EXPECT_EQ(s.light_count, lights);

    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::longer_cutoff), false, message), Change::scene);
    EXPECT_EQ(s.scene.attenuation.cutoff, 1e-4);
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::gbuffer_precision), false, message), Change::views);
    EXPECT_TRUE(s.fp16);

    const bool automatic = s.auto_exposure;
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::auto_exposure), true, message), Change::none);
    EXPECT_EQ(s.auto_exposure, automatic);  // flying, the key moves the camera up instead
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::auto_exposure), false, message), Change::none);
    EXPECT_EQ(s.auto_exposure, !automatic);

    for (viewer::KeyAction a : {viewer::KeyAction::fly, viewer::KeyAction::reset_camera, viewer::KeyAction::frame_scene,
                                viewer::KeyAction::screenshot, viewer::KeyAction::quit})
        EXPECT_EQ(s.apply_key(binding_key(a), false, message), std::nullopt);
    EXPECT_EQ(s.apply_key(code_of("F1"), false, message), Change::none);
    EXPECT_FALSE(s.overlay_shown);
}

// Catches: an edit of a view the method lacks taken silently, the panel's lights not marked
// changed (the scene would keep its old generators).
TEST(ViewSettings, EditsAreCheckedAgainstTheMethod) {
    using viewer::Change;
    using Setting = viewer::SettingEdit::Setting;
    viewer::ViewSettings s = default_settings(render::Method::deferred, VIEW_LIT);
    std::string message;
    EXPECT_EQ(s.apply({Setting::view, VIEW_ERROR_BOUND, 0}, message), Change::none);
    EXPECT_EQ(s.view, VIEW_LIT);
    EXPECT_NE(message.find("has no error-bound view"), std::string::npos) << message;
    EXPECT_EQ(s.apply({Setting::lights, 0, 100}, message), Change::scene);
    EXPECT_EQ(s.light_count, 100);
    EXPECT_TRUE(s.lights_changed);
    EXPECT_EQ(s.apply({Setting::exposure, 0, 0.5}, message), Change::none);
    EXPECT_FALSE(s.auto_exposure);
    EXPECT_EQ(s.exposure, 0.5);
    EXPECT_EQ(s.controls().lights, 100);
    EXPECT_FALSE(s.controls().has_error);
}

// SPACE pauses and plays the lights' motion, which a change of the light count keeps.
// Catches: the key not bound, a toggle that changes the scene (a needless rebuild), --lights or the
// L key dropping the generators' motion (the lights would stand still at another count).
TEST(ViewSettings, SpacePausesMovingLightsAndTheLightCountKeepsTheirMotion) {
    using viewer::Change;
    viewer::ViewSettings s = default_settings(render::Method::deferred_tree, VIEW_LIT);
    std::string message;
    EXPECT_EQ(s.apply_key(GLFW_KEY_SPACE, false, message), Change::none);
    EXPECT_NE(message.find("do not move"), std::string::npos) << message;
    EXPECT_FALSE(s.controls().lights_time);
    s.lights_playing = true;
    s.scene.light_generators[0].motion = {scene::MotionKind::orbit, 1.0};
    s.scene.time = 2.5;
    EXPECT_EQ(s.controls().lights_time, 2.5);
    EXPECT_EQ(s.apply_key(GLFW_KEY_SPACE, false, message), Change::none);
    EXPECT_FALSE(s.lights_playing);
    EXPECT_EQ(message, "lights paused");
    EXPECT_FALSE(s.controls().lights_playing);
    EXPECT_EQ(s.apply_key(GLFW_KEY_SPACE, true, message), Change::none);
    EXPECT_TRUE(s.lights_playing);
    EXPECT_EQ(s.apply_key(binding_key(viewer::KeyAction::more_lights), false, message), Change::scene);
    const scene::Scene more = s.budget_scene();
    ASSERT_EQ(more.light_generators.size(), 1u);
    EXPECT_EQ(more.light_generators[0].motion.kind, scene::MotionKind::orbit);
    EXPECT_EQ(more.time, 2.5);
}

TEST(ViewerScript, ParsesEveryEventInFrameOrder) {
    const auto events = viewer::parse_script(
        "# comment\n3 key V\n1 drag middle 4 -2 shift\n2 resize 0 0\n"
        "5 hold W 10\n6 wheel -1.5\n7 screenshot out/dir\n",
        "s.txt");
    ASSERT_EQ(events.size(), 6u);
    using Kind = viewer::ScriptEvent::Kind;
    EXPECT_EQ(events[0].frame, 1);
    EXPECT_EQ(events[0].kind, Kind::drag);
    EXPECT_EQ(events[0].dx, 4.0);
    EXPECT_EQ(events[0].dy, -2.0);
    EXPECT_TRUE(events[0].shift);
    EXPECT_EQ(events[1].kind, Kind::resize);
    EXPECT_EQ(events[1].width, 0);
    EXPECT_EQ(events[2].kind, Kind::key);
    EXPECT_EQ(events[2].key, 'V');
    EXPECT_EQ(events[3].kind, Kind::hold);
    EXPECT_EQ(events[3].frames, 10);
    EXPECT_EQ(events[4].dx, -1.5);
    EXPECT_EQ(events[5].path, "out/dir");
}

// What parse_script says of `text` as the file s.txt ("no error" where it takes it).
std::string script_error(const std::string& text) {
    try {
        viewer::parse_script(text, "s.txt");
    } catch (const viewer::ScriptError& e) {
        return e.what();
    }
    return "no error";
}

// `set NAME VALUE`, the panel's edits as a script writes them: each setting by its name, within its
// bounds; what is outside them refused in one line naming the file, the line and the bounds.
TEST(ViewerScript, SetLinesAreThePanelsEditsWithinTheirBounds) {
    const auto events = viewer::parse_script(
        "0 set method deferred-tree\n0 set view error-bound\n1 set error 0.25\n1 set cutoff 0\n"
        "2 set exposure auto\n2 set exposure 3.5\n3 set lights 1000000\n",
        "s.txt");
    ASSERT_EQ(events.size(), 7u);
    using S = viewer::SettingEdit::Setting;
    for (const auto& e : events) EXPECT_EQ(e.kind, viewer::ScriptEvent::Kind::set);
    EXPECT_EQ(events[0].edit.setting, S::method);
    EXPECT_EQ(events[0].edit.choice, int(render::Method::deferred_tree));
    EXPECT_EQ(events[1].edit.setting, S::view);
    EXPECT_EQ(events[1].edit.choice, VIEW_ERROR_BOUND);
    EXPECT_EQ(events[2].edit.value, 0.25);
    EXPECT_EQ(events[3].edit.setting, S::cutoff);
    EXPECT_EQ(events[4].edit.value, 0.0);  // automatic
    EXPECT_EQ(events[5].edit.value, 3.5);
    EXPECT_EQ(events[6].edit.value, 1e6);
    EXPECT_EQ(script_error("0 set cutoff 1.5\n"), "s.txt:1: set cutoff: '1.5' is not a number in 0..1");
    EXPECT_EQ(script_error("0 set error nan\n"), "s.txt:1: set error: 'nan' is not a number in 0..1");
    EXPECT_EQ(script_error("0 set lights 2.5\n"), "s.txt:1: set lights: '2.5' is not a number in 0..1000000, whole");
    EXPECT_EQ(script_error("0 set lights 1000001\n"),
              "s.txt:1: set lights: '1000001' is not a number in 0..1000000, whole");
    EXPECT_EQ(script_error("0 set exposure 0\n"), "s.txt:1: set exposure: '0' is not a number in 1e-6..1e6 (or auto)");
    EXPECT_EQ(script_error("0 set exposure 2x\n"), "s.txt:1: set exposure: '2x' is not a number in 1e-6..1e6 (or auto)");
    EXPECT_EQ(script_error("0 set method phong\n").rfind("s.txt:1: set method: 'phong' is not one of deferred, ", 0), 0u);
    EXPECT_EQ(script_error("0 set view lit-up\n").rfind("s.txt:1: set view: 'lit-up' is not one of lit, ", 0), 0u);
    EXPECT_EQ(script_error("0 set speed 2\n"),
              "s.txt:1: set unknown setting 'speed' (method, view, error, cutoff, exposure, lights)");
    EXPECT_EQ(script_error("0 set cutoff\n"),
              "s.txt:1: set: expected NAME VALUE (method, view, error, cutoff, exposure, lights)");
}

// Catches: a script error that does not name the file and the line, or that is skipped silently.
TEST(ViewerScript, ErrorsNameFileAndLine) {
    EXPECT_EQ(script_error("0 key V\n1 key NOPE\n"), "s.txt:2: unknown key 'NOPE'");
    EXPECT_EQ(script_error("x key V\n"), "s.txt:1: expected a frame number first");
    EXPECT_EQ(script_error("0 drag right 1 1\n"), "s.txt:1: drag: the button is left or middle, not 'right'");
    EXPECT_EQ(script_error("0 resize 5\n"), "s.txt:1: resize: expected WIDTH HEIGHT, each 0..16384");
    EXPECT_EQ(script_error("0 key V extra\n"), "s.txt:1: unexpected 'extra' at the end of the line");
    // Every number bounded (a hold of 0 frames, the wheel 1e308, NaN drags, a frame past the limit).
    EXPECT_EQ(script_error("0 hold W 0\n"), "s.txt:1: hold: expected a number of frames in 1..10000000");
    EXPECT_EQ(script_error("0 wheel 1e308\n"), "s.txt:1: wheel: expected a number of steps in -1000..1000");
    EXPECT_EQ(script_error("0 drag left nan 0\n"),
              "s.txt:1: drag: expected left|middle DX DY, each of DX and DY in -1e5..1e5 pixels");
    EXPECT_EQ(script_error("0 drag left 100001 0\n"),
              "s.txt:1: drag: expected left|middle DX DY, each of DX and DY in -1e5..1e5 pixels");
    EXPECT_EQ(script_error("10000001 key V\n"), "s.txt:1: frame 10000001 is not in 0..10000000");
    EXPECT_EQ(script_error("0 wheel 1000\n0 hold W 10000000\n0 drag middle -100000 100000\n"), "no error");
}

std::uint64_t estimated_bytes(scene::Scene s, int width, int height, bool light_lists) {
    s.width = width;
    s.height = height;
    std::uint64_t total = 0;
    for (const scene::MemoryNeed& n : scene::estimate_memory(s, light_lists, "--size")) total += n.bytes;
    return total;
}

// Catches: a resize that is not checked against the memory budget (the view's targets at the new
// size allocated anyway), one refused within the budget, and a refusal that does not say what is
// kept. The budget lies between what the default scene needs at 160x90 and at 1200x700.
TEST(ViewLimits, AResizeBeyondTheBudgetIsRefused) {
    const scene::Scene s = scene::default_scene();
    const std::uint64_t small = estimated_bytes(s, 160, 90, true), large = estimated_bytes(s, 1200, 700, true);
    ASSERT_LT(small, large);
    const scene::MemoryBudget budget{(small + large) / 2, "--max-memory (test)"};
    const auto deferred = render::Method::deferred;
    const std::string refused = viewer::resize_refusal(s, {160, 90}, {1200, 700}, deferred, budget);
    EXPECT_EQ(refused.rfind("resize to 1200x700 refused, keeping 160x90: the window: the render needs about ", 0), 0u)
        << refused;
    EXPECT_NE(refused.find("--max-memory (test)"), std::string::npos) << refused;
    EXPECT_EQ(refused.find('\n'), std::string::npos) << "one line";
    EXPECT_EQ(viewer::resize_refusal(s, {160, 90}, {200, 120}, deferred, budget), "");
    // Exactly at the budget fits; one byte less does not.
    const std::uint64_t at_200x120 = estimated_bytes(s, 200, 120, true);
    EXPECT_EQ(viewer::resize_refusal(s, {160, 90}, {200, 120}, deferred, {at_200x120, "exact"}), "");
    EXPECT_NE(viewer::resize_refusal(s, {160, 90}, {200, 120}, deferred, {at_200x120 - 1, "exact"}), "");
    // The tile lists are the tiled method's only: without them the same size can fit.
    const std::uint64_t naive = estimated_bytes(s, 1200, 700, false);
    ASSERT_LT(naive, large);
    EXPECT_EQ(viewer::resize_refusal(s, {160, 90}, {1200, 700}, render::Method::deferred_naive, {naive, "naive"}), "");
    EXPECT_NE(viewer::resize_refusal(s, {160, 90}, {1200, 700}, deferred, {naive, "naive"}), "");
}

// Catches: a GPU origin that is never moved (coordinates of magnitude d + r round (1 + d / r)
// times render's), one moved while orbiting (an upload per mouse drag), and a threshold other
// than rebase_factor times the distance the camera looks at.
TEST(ViewLimits, TheOriginFollowsTheCameraBeyondThreeTimesItsDistanceToTheTarget) {
    const glm::dvec3 origin(0.0, 0.0, 5.0);
    const auto camera = [](glm::dvec3 position, glm::dvec3 target) { return camera_at(position, target); };
    EXPECT_FALSE(viewer::needs_rebase(camera(origin, {0, 0, 0}), origin));
    // Orbiting about the target (r = 5) stays within 2r of where it started: never re-based.
    EXPECT_FALSE(viewer::needs_rebase(camera({0, 0, -5}, {0, 0, 0}), origin));
    EXPECT_FALSE(viewer::needs_rebase(camera({5, 0, 0}, {0, 0, 0}), origin));
    // Flying (eye and target together, r = 5): up to 3r = 15 units kept, beyond re-based.
    EXPECT_FALSE(viewer::needs_rebase(camera({0, 0, 5 - 15.0}, {0, 0, -15.0}), origin));
    EXPECT_TRUE(viewer::needs_rebase(camera({0, 0, 5 - 15.001}, {0, 0, -15.001}), origin));
    EXPECT_TRUE(viewer::needs_rebase(camera({0, 0, 5 - 1e5}, {0, 0, -1e5}), origin));
    // Dollied in to r = 1 near where it started: 4 units away is past 3r.
    EXPECT_TRUE(viewer::needs_rebase(camera({0, 0, 1}, {0, 0, 0}), origin));
    EXPECT_EQ(viewer::rebase_factor, 3.0);
}

}  // namespace
