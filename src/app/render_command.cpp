// shadelab render: one scene, one method, the output contract of the README ("shadelab render").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli.h"
#include "app/commands.h"
#include "gpu/context.h"
#include "io/image_files.h"
#include "io/output_dir.h"
#include "io/render_output.h"
#include "render/renderer.h"
#include "render/sampled_reference.h"
#include "scene/default_scene.h"
#include "scene/lights.h"
#include "scene/message_format.h"
#include "scene/prepared_scene.h"
#include "scene/scene_budget.h"
#include "scene/scene_file.h"

namespace app {

std::string render_help() {
    return "usage: shadelab render [flags]\n"
           "\n"
           "  --scene FILE     scene JSON (docs/scene-format.md); default: the embedded default scene\n"
           "  --method M       one of (docs/methods.md; default: deferred):\n" +
           render::method_help("                     ") +
           "  --size WxH       image size, overrides the scene's\n"
           "  --lights N       replace the scene's generated lights by N generated over its bounds\n"
           "  --cutoff E       accuracy target in radiance units: lights without a range stop where\n"
           "                   att(r) max(L_i) <= E (overrides the scene's attenuation.cutoff)\n"
           "  --error E        deferred-tree's bound, 0..1: each pixel proves |tree - exact| <= E x exact\n"
           "                   (overrides the scene's attenuation.tree_error; default 0.05)\n"
           "  --tree-min-lights N  deferred-tree: with fewer point lights, every light exactly, by\n"
           "                   deferred-naive's passes, which cost less there than a cut (overrides the\n"
           "                   scene's attenuation.tree_min_lights; default " +
           std::to_string(scene::default_tree_min_lights) +
           "; 0: always cut)\n"
           "  --time T         the instant rendered, in seconds: where the generators' moving lights are\n"
           "                   (their motion, docs/scene-format.md); overrides the scene's time\n"
           "                   (default 0)\n"
           "  --area-lights A  samples | integrals: how the reference method shades area lights, as\n"
           "                   their point-light samples (default) or as the integrals the samples\n"
           "                   converge to (the exact image; timings.json: their error estimate)\n"
           "  --no-specialise  keep every lighting feature decided at run time (for measuring)\n"
           "  --gbuffer P      fp32 | fp16: precision of G-buffer positions and normals; default fp32;\n"
           "                   fp16 falls back to fp32 with a warning where the scene reaches more\n"
           "                   than 32752 units (65504 / 2) from the camera\n"
           "  --frames N       render N timed frames (after one warm-up frame when N > 1) and report\n"
           "                   median pass times; default 1, whose times include compiling the\n"
           "                   pipelines at their first use (lavapipe compiles at the first dispatch)\n"
           "  --exposure E     multiplier before tone mapping color.png (color.exr is never scaled), or\n"
           "                   'auto': the geometric mean of the image's luminance to mid grey (0.18);\n"
           "                   default the scene's image.exposure, else auto (scene.json and\n"
           "                   timings.json record the one color.png used; --exposure 1: the raw scale)\n"
           "  --device NAME    use the Vulkan device whose name contains NAME; default: the best one\n"
           "  --validate       enable VK_LAYER_KHRONOS_validation with synchronization validation;\n"
           "                   any validation error fails the run\n"
           "  --check-pixels K compare K pixels spread over the image (a lattice) with the CPU double\n"
           "                   model, every light at full reach (no cutoff): errors, and for deferred-tree\n"
           "                   the pixels beyond their proven bound, in timings.json (sampled_reference);\n"
           "                   deferred methods; default 0 (none); costs K x lights model evaluations\n"
           "  --max-memory S   memory the render may take (e.g. 2G, 512M); default: half the memory\n"
           "                   available; a scene estimated to need more is refused before rendering\n"
           "  --out DIR        output folder; default: out\n"
           "\n"
           "DIR receives color.exr, aov.exr (deferred methods), color.png, scene.json and timings.json;\n"
           "it appears only when the whole render succeeded, and replaces only a folder holding nothing\n"
           "but those files. One run at a time may write a given DIR; a second one exits at once.\n";
}

namespace {

namespace fs = std::filesystem;

// io::OutputDir finds a dangling symbolic link as --out only when it moves the finished output
// into place, after the whole render: refuse it before rendering.
void check_out_path(const std::string& out) {
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(out, ec)) && !fs::exists(out, ec))
        throw CliError("--out: '" + out + "' is a symbolic link to '" + fs::read_symlink(out, ec).string() +
                       "', which does not exist");
}

// The limits only the device knows, named as the input checks name them.
void check_device_limits(const scene::Scene& scene, const gpu::Context& ctx, const std::string& size_field) {
    const uint32_t max_edge = ctx.properties.limits.maxImageDimension2D;
    const auto too_large = [&](int w, int h) { return uint32_t(w) > max_edge || uint32_t(h) > max_edge; };
    const auto size = [](int w, int h) { return std::to_string(w) + "x" + std::to_string(h); };
    const std::string allows =
        " is larger than the " + std::to_string(max_edge) + " per edge that " + ctx.device_name() + " allows";
    if (too_large(scene.width, scene.height)) throw CliError(size_field + ": " + size(scene.width, scene.height) + allows);
    for (const scene::Texture& t : scene.textures)
        if (too_large(t.width, t.height))
            throw std::runtime_error(scene.source + ": texture \"" + t.name + "\": " + size(t.width, t.height) + allows);
}

}  // namespace

int run_render(const std::vector<std::string>& args) {
    if (std::find(args.begin(), args.end(), "--help") != args.end()) {
        std::fputs(render_help().c_str(), stdout);
        return 0;
    }
    const Flags flags(args,
                      {"scene", "method", "size", "lights", "cutoff", "error", "tree-min-lights", "frames", "exposure",
                       "device", "gbuffer", "max-memory", "check-pixels", "area-lights", "time", "out"},
                      {"validate", "no-specialise"});
    const render::Method method = [&] {
        const std::string name = flags.text("method").value_or("deferred");
        auto m = render::parse_method(name);
        if (!m) throw CliError("--method: '" + name + "' is not one of " + render::method_names());
        return *m;
    }();
    const int frames = int(flags.integer("frames", 1, 10000).value_or(1));
    const std::string precision = flags.text("gbuffer").value_or("fp32");
    if (precision != "fp32" && precision != "fp16") throw CliError("--gbuffer: '" + precision + "' is not fp32 or fp16");
    // "auto": from the image, after rendering (png_exposure); a number: as given; without the flag,
    // the scene's image.exposure, else auto (below, once the scene is loaded): a preview that shows
    // the image, as the viewer's does, where exposure 1 leaves a floor under 4096 lights white.
    const bool auto_exposure = flags.text("exposure") == "auto";
    const std::optional<double> exposure_flag = auto_exposure ? std::nullopt : flags.number("exposure", 1e-6, 1e6);
    const auto size = flags.size("size", scene::max_image_edge);
    const auto light_count = flags.integer("lights", 0, 1000000);
    const auto cutoff = flags.number("cutoff", 0.0, 1e30);
    const auto tree_error = flags.number("error", 0.0, 1.0);
    const std::optional<int> min_lights = tree_min_lights(flags);
    const auto time = flags.number("time", -1e9, 1e9);
    const int check_pixels = int(flags.integer("check-pixels", 0, 1 << 20).value_or(0));
    if (check_pixels > 0 && (!render::is_deferred(method) || method == render::Method::reference))
        throw CliError("--check-pixels: " + render::method_name(method) +
                       " has no G-buffer to shade the model on; use a deferred method");
    const std::string area_lights = flags.text("area-lights").value_or("samples");
    if (area_lights != "samples" && area_lights != "integrals")
        throw CliError("--area-lights: '" + area_lights + "' is not samples or integrals");
    if (area_lights == "integrals" && method != render::Method::reference)
        throw CliError("--area-lights integrals: only the reference method integrates area lights (got --method " +
                       render::method_name(method) + ")");
    const scene::MemoryBudget budget = memory_budget(flags);
    const std::string out_path = flags.text("out").value_or("out");
    check_out_path(out_path);

    scene::Scene loaded =
        flags.has("scene") ? scene::load_scene_file(*flags.text("scene"), budget) : scene::default_scene();
    for (const std::string& w : loaded.warnings)
        std::fprintf(stderr, "shadelab render: warning: %s\n", scene::printable(w).c_str());
    if (size) std::tie(loaded.width, loaded.height) = *size;
    if (light_count) scene::replace_lights(loaded, int(*light_count));
    if (cutoff) loaded.attenuation.cutoff = *cutoff;
    if (tree_error) loaded.tree_error = *tree_error;
    if (min_lights) loaded.tree_min_lights = *min_lights;
    if (time) {
        loaded.time = *time;
        if (!scene::has_moving_lights(loaded))
            std::fprintf(stderr, "shadelab render: warning: --time: no light of the scene moves\n");
    }
    const std::optional<double> exposure = auto_exposure ? std::nullopt : exposure_flag ? exposure_flag : loaded.exposure;
    const std::string size_field = size ? "--size" : loaded.source + ": image";
    scene::check_scene_budget(loaded, budget, render::uses_tile_lists(method), size_field);
    // The exact image's scene for --check-pixels: every light at full reach (no cutoff, so no
    // light left out or given a range by it; a light's own range stays).
    std::optional<scene::PreparedScene> exact;
    if (check_pixels > 0) {
        scene::Scene unlimited = loaded;
        unlimited.attenuation.cutoff = 0.0;
        exact = scene::prepare(std::move(unlimited));
    }
    // Prepared here, so that scene.json lists what is rendered.
    const scene::PreparedScene prepared = scene::prepare(std::move(loaded));
    const scene::Scene& scene = prepared.scene();
    if (prepared.lights_below_cutoff() > 0)
        std::fprintf(stderr, "shadelab render: %d lights never exceed the cutoff and are left out\n",
                     prepared.lights_below_cutoff());

    // Claim the output folder before the (possibly long) render, so a bad --out fails fast.
    io::OutputDir out(out_path, io::render_output_names);

    const bool validate = flags.has("validate");
    auto ctx = gpu::create_context({flags.text("device").value_or(""), validate});
    check_device_limits(scene, *ctx, size_field);
    std::fprintf(stderr, "shadelab render: %s, %dx%d, %zu lights, %s on %s\n", scene::printable(scene.source).c_str(),
                 scene.width, scene.height, scene.point_lights.size() + scene.directional_lights.size(),
                 render::method_name(method).c_str(), ctx->device_name().c_str());

    render::Renderer renderer(*ctx);
    render::RenderOptions options{method, frames, !flags.has("no-specialise"), frames > 1 ? 1 : 0, precision == "fp16"};
    options.area_integrals = area_lights == "integrals";
    if (options.area_integrals && !prepared.area_lights().empty())
        std::fprintf(stderr, "shadelab render: integrating %zu area lights at every pixel on the CPU...\n",
                     prepared.area_lights().size());
    const render::Frame frame = renderer.render(prepared, options);
    if (!frame.tree_fallback.empty())
        std::fprintf(stderr, "shadelab render: deferred-tree shades with %s's passes: %s\n",
                     render::method_name(frame.shaded_as).c_str(), frame.tree_fallback.c_str());
    if (!frame.gbuffer_fallback.empty())
        std::fprintf(stderr, "shadelab render: warning: --gbuffer fp16: %s; rendering with fp32\n",
                     frame.gbuffer_fallback.c_str());

    std::optional<render::SampledCheck> sampled;
    if (exact) {
        std::fprintf(stderr, "shadelab render: the CPU model at %d pixels, every light at full reach...\n",
                     int(render::sample_pixels(scene.width, scene.height, check_pixels).size()));
        sampled = render::check_sampled_pixels(frame, exact->scene(), check_pixels);
        std::fprintf(stderr,
                     "shadelab render: %d covered pixels against the model: relative error max %.3g, mean %.3g (%.0f ms)",
                     sampled->compared, sampled->max_relative, sampled->mean_relative, sampled->ms);
        if (method == render::Method::deferred_tree)
            std::fprintf(stderr, "; proven bound max %.3g, %d pixels beyond it", sampled->max_bound, sampled->over_bound);
        std::fprintf(stderr, "\n");
    }
    io::write_render_output(out, prepared, frame, io::run_info(*ctx, validate), io::png_exposure(frame, exposure),
                            sampled ? &*sampled : nullptr);

    std::fprintf(stderr, "shadelab render: ");
    for (const render::PassTime& p : frame.passes) std::fprintf(stderr, "%s %.2f ms, ", p.name.c_str(), p.median_ms);
    std::fprintf(stderr, "total %.2f ms; wrote %s\n", frame.total.median_ms, scene::printable(out_path).c_str());
    return 0;
}

}  // namespace app
