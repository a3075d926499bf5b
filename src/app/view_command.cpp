// shadelab view: the windowed viewer over the passes render and bench run.
#include <algorithm>
#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "scene/default_scene.h"
#include "scene/lights.h"
#include "scene/message_format.h"
#include "scene/scene_budget.h"
#include "scene/scene_file.h"
#include "viewer/keys.h"
#include "viewer/script.h"
#include "viewer/viewer.h"

namespace app {

const char* const view_help =
    "usage: shadelab view [--scene FILE|.gltf|.glb] [--method M] [--size WxH] [--lights N] [--cutoff E]\n"
    "                     [--error E] [--tree-min-lights N] [--gbuffer fp32|fp16] [--vsync on|off]\n"
    "                     [--exposure E|auto] [--validate] [--device NAME] [--frames N] [--screenshot DIR]\n"
    "                     [--script FILE] [--max-memory SIZE] [--view NAME] [--fullscreen]\n"
    "                     [--benchmark SECONDS [--benchmark-out FILE]]\n"
    "\n"
    "A window onto the same passes as `shadelab render` (needs a display: DISPLAY or WAYLAND_DISPLAY;\n"
    "`shadelab render` works headless). Defaults as render's: the embedded default scene, deferred.\n"
    "  --size WxH       the window's size; default the scene's image size\n"
    "  --vsync on|off   off: MAILBOX or IMMEDIATE presentation where offered; default on (FIFO)\n"
    "  --exposure E     a fixed exposure, or auto: the image's geometric mean to mid grey; default\n"
    "                   the scene's image.exposure (a screenshot's scene.json records it), else auto\n"
    "  --view NAME      the view shown first (V steps through them): lit (default), position, normal,\n"
    "                   albedo, specular, shininess, evaluations, efficiency, difference, error-bound\n"
    "  --fullscreen     fill the primary monitor, at its video mode's size (instead of --size)\n"
    "  --frames N       show N frames, then exit (with --screenshot, write the last view there)\n"
    "  --screenshot DIR where P writes the render output folder (color.exr, aov.exr, color.png,\n"
    "                   scene.json, timings.json) of the current view; default shadelab-screenshot-N\n"
    "  --script FILE    scripted input: keys, drags, wheel, resizes and screenshots at given frames\n"
    "                   (the format: src/viewer/script.h)\n"
    "  --benchmark S    run S seconds on a fixed camera path (one turn about the scene camera's target),\n"
    "                   then write every frame's GPU, CPU and per-pass times (median, p95, p99, fps,\n"
    "                   the presentation's share) to --benchmark-out (default benchmark.json) and\n"
    "                   print one line; the first 2 frames are left out as warm-up\n"
    "\n"
    "keys:\n";

int run_view(const std::vector<std::string>& args) {
    if (std::find(args.begin(), args.end(), "--help") != args.end()) {
        std::fputs(view_help, stdout);
        std::fputs(viewer::key_help().c_str(), stdout);
        return 0;
    }
    const Flags flags(
        args,
        {"scene", "method", "size", "lights", "cutoff", "error", "tree-min-lights", "gbuffer", "vsync", "exposure",
         "device", "frames", "screenshot", "script", "max-memory", "view", "benchmark", "benchmark-out"},
        {"validate", "fullscreen"});
    viewer::ViewerOptions o;
    const std::string method = flags.text("method").value_or("deferred");
    const auto m = render::parse_method(method);
    if (!m) throw CliError("--method: '" + method + "' is not one of " + render::method_names());
    o.method = *m;
    const std::string precision = flags.text("gbuffer").value_or("fp32");
    if (precision != "fp32" && precision != "fp16") throw CliError("--gbuffer: '" + precision + "' is not fp32 or fp16");
    o.gbuffer_fp16 = precision == "fp16";
    const std::string vsync = flags.text("vsync").value_or("on");
    if (vsync != "on" && vsync != "off") throw CliError("--vsync: '" + vsync + "' is not on or off");
    o.vsync = vsync == "on";
    if (flags.text("exposure").value_or("auto") != "auto") o.exposure = flags.number("exposure", 1e-6, 1e6);
    o.frames = int(flags.integer("frames", 1, 1000000).value_or(0));
    o.benchmark_s = flags.number("benchmark", 0.1, 86400.0).value_or(0.0);
    o.benchmark_out = flags.text("benchmark-out").value_or("benchmark.json");
    if (flags.has("benchmark-out") && !flags.has("benchmark")) throw CliError("--benchmark-out needs --benchmark");
    if (flags.has("benchmark") && (flags.has("frames") || flags.has("script")))
        throw CliError("--benchmark drives the camera for its seconds: not with --frames or --script");
    o.screenshot_dir = flags.text("screenshot").value_or("");
    o.validate = flags.has("validate");
    o.fullscreen = flags.has("fullscreen");
    if (flags.has("view")) {
        const std::string name = *flags.text("view");
        const auto view = viewer::parse_view(name);
        if (!view) throw CliError("--view: '" + name + "' is not one of " + viewer::view_names());
        if (!viewer::has_view(*view, o.method))
            throw CliError("--view: " + render::method_name(o.method) + " has no " + name + " view");
        o.view = *view;
    }
    o.device = flags.text("device").value_or("");
    if (flags.has("script")) {
        try {
            o.script = viewer::load_script(*flags.text("script"));
        } catch (const viewer::ScriptError& e) {
            throw CliError(std::string("--script: ") + e.what());
        }
    }
    const auto size = flags.size("size", scene::max_image_edge);
    const auto lights = flags.integer("lights", 0, 1000000);
    const auto cutoff = flags.number("cutoff", 0.0, 1e30);
    const auto tree_error = flags.number("error", 0.0, 1.0);
    const std::optional<int> min_lights = tree_min_lights(flags);
    const scene::MemoryBudget budget = memory_budget(flags);
    o.budget = budget;
    // Before anything opens: without a window system there is nothing to show.
    if (!viewer::has_display())
        throw std::runtime_error(
            "needs a display (DISPLAY or WAYLAND_DISPLAY is not set); `shadelab render` works headless");

    o.scene = flags.has("scene") ? scene::load_scene_file(*flags.text("scene"), budget) : scene::default_scene();
    for (const std::string& w : o.scene.warnings)
        std::fprintf(stderr, "shadelab view: warning: %s\n", scene::printable(w).c_str());
    if (size) std::tie(o.scene.width, o.scene.height) = *size;
    if (lights) scene::replace_lights(o.scene, int(*lights));
    if (cutoff) o.scene.attenuation.cutoff = *cutoff;
    if (tree_error) o.scene.tree_error = *tree_error;
    if (min_lights) o.scene.tree_min_lights = *min_lights;
    // A screenshot's scene.json records its exposure: shown with it, where --exposure does not say.
    if (!flags.has("exposure") && o.scene.exposure) o.exposure = o.scene.exposure;
    scene::check_scene_budget(o.scene, budget, render::uses_tile_lists(o.method),
                              size ? "--size" : o.scene.source + ": image");
    return viewer::run_viewer(o);
}

}  // namespace app
