// shadelab render: one scene, one method, the output contract of design.md.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/cli.h"
#include "app/commands.h"
#include "gpu/context.h"
#include "io/image_files.h"
#include "io/output_dir.h"
#include "io/reports.h"
#include "render/renderer.h"
#include "scene/default_scene.h"
#include "scene/lights.h"
#include "scene/scene_file.h"

namespace app {

const char* const render_help =
    "usage: shadelab render [flags]\n"
    "\n"
    "  --scene FILE     scene JSON (docs/scene-format.md); default: the embedded default scene\n"
    "  --method M       deferred (G-buffer, tiled light culling, compute lighting) |\n"
    "                   deferred-naive (every light at every pixel) | reference (the CPU\n"
    "                   double-precision model on the same G-buffer) | flat | gouraud |\n"
    "                   forward-phong (forward rendering, docs/methods.md); default: deferred\n"
    "  --size WxH       image size, overrides the scene's\n"
    "  --lights N       replace the scene's generated lights by N generated over its bounds\n"
    "  --cutoff E       accuracy target in radiance units: lights without a range stop where\n"
    "                   att(r) max(L_i) <= E (overrides the scene's attenuation.cutoff)\n"
    "  --no-specialise  keep every lighting feature decided at run time (for measuring)\n"
    "  --gbuffer P      fp32 | fp16: precision of G-buffer positions and normals; default fp32;\n"
    "                   fp16 falls back to fp32 with a warning where the scene reaches more\n"
    "                   than 32752 units (65504 / 2) from the camera\n"
    "  --frames N       render N timed frames (after one warm-up frame when N > 1) and report\n"
    "                   median pass times; default 1, whose times include compiling the\n"
    "                   pipelines at their first use (lavapipe compiles at the first dispatch)\n"
    "  --exposure E     multiplier before tone mapping color.png; default 1\n"
    "  --device NAME    use the Vulkan device whose name contains NAME; default: the best one\n"
    "  --validate       enable VK_LAYER_KHRONOS_validation with synchronization validation;\n"
    "                   any validation error fails the run\n"
    "  --out DIR        output folder; default: out\n"
    "\n"
    "DIR receives color.exr, aov.exr (deferred methods), color.png, scene.json and timings.json;\n"
    "it appears only when the whole render succeeded.\n";

namespace {

const std::vector<std::string> output_names = {"color.exr", "aov.exr", "color.png", "scene.json", "timings.json"};

std::vector<io::ExrChannel> planar(const std::vector<glm::vec4>& pixels, const std::vector<std::string>& names) {
    std::vector<io::ExrChannel> channels;
    for (size_t c = 0; c < names.size(); ++c) {
        io::ExrChannel ch{names[c], {}};
        ch.values.reserve(pixels.size());
        for (const glm::vec4& p : pixels) ch.values.push_back(p[int(c)]);
        channels.push_back(std::move(ch));
    }
    return channels;
}

void write_color_exr(const std::string& path, const render::Frame& f) {
    std::vector<glm::vec4> pixels(f.color.size() / 4);
    for (size_t i = 0; i < pixels.size(); ++i)
        pixels[i] = {f.color[4 * i], f.color[4 * i + 1], f.color[4 * i + 2], f.color[4 * i + 3]};
    io::write_exr(path, f.width, f.height, planar(pixels, {"R", "G", "B", "A"}));
}

void write_aov_exr(const std::string& path, const render::GBufferContents& g) {
    std::vector<glm::vec4> world(g.position.size());  // the contract's P is world space
    for (size_t i = 0; i < world.size(); ++i) world[i] = glm::vec4(glm::vec3(g.world_position(i)), g.position[i].w);
    auto channels = planar(world, {"P.X", "P.Y", "P.Z", "A"});
    for (auto&& c : planar(g.normal, {"N.X", "N.Y", "N.Z", "shininess"})) channels.push_back(std::move(c));
    for (auto&& c : planar(g.albedo, {"albedo.R", "albedo.G", "albedo.B"})) channels.push_back(std::move(c));
    for (auto&& c : planar(g.specular, {"specular.R", "specular.G", "specular.B"})) channels.push_back(std::move(c));
    io::write_exr(path, g.width, g.height, channels);
}

}  // namespace

int run_render(const std::vector<std::string>& args) {
    if (std::find(args.begin(), args.end(), "--help") != args.end()) {
        std::fputs(render_help, stdout);
        return 0;
    }
    const Flags flags(args, {"scene", "method", "size", "lights", "cutoff", "frames", "exposure", "device", "gbuffer", "out"},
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
    const double exposure = flags.number("exposure", 1e-6, 1e6).value_or(1.0);
    const auto size = flags.size("size", 16384);
    const auto light_count = flags.integer("lights", 0, 1000000);
    const auto cutoff = flags.number("cutoff", 0.0, 1e30);

    scene::Scene scene = flags.has("scene") ? scene::load_scene_file(*flags.text("scene")) : scene::default_scene();
    for (const std::string& w : scene.warnings) std::fprintf(stderr, "shadelab render: warning: %s\n", w.c_str());
    if (size) std::tie(scene.width, scene.height) = *size;
    if (light_count) scene::replace_lights(scene, int(*light_count));
    if (cutoff) scene.attenuation.cutoff = *cutoff;
    const int below_cutoff = scene::prepare_lights(scene);  // so that scene.json lists what is rendered
    if (below_cutoff > 0)
        std::fprintf(stderr, "shadelab render: %d lights never exceed the cutoff and are left out\n", below_cutoff);

    // Claim the output folder before the (possibly long) render, so a bad --out fails fast.
    io::OutputDir out(flags.text("out").value_or("out"), output_names);

    const bool validate = flags.has("validate");
    auto ctx = gpu::create_context({flags.text("device").value_or(""), validate});
    std::fprintf(stderr, "shadelab render: %s, %dx%d, %zu lights, %s on %s\n", scene.source.c_str(), scene.width,
                 scene.height, scene.point_lights.size() + scene.directional_lights.size(),
                 render::method_name(method).c_str(), ctx->device_name().c_str());

    render::Renderer renderer(*ctx);
    render::Frame frame = renderer.render(scene, {method, frames, !flags.has("no-specialise"), frames > 1 ? 1 : 0, precision == "fp16"});
    frame.lights_below_cutoff = below_cutoff;
    if (!frame.gbuffer_fallback.empty())
        std::fprintf(stderr, "shadelab render: warning: --gbuffer fp16: %s; rendering with fp32\n", frame.gbuffer_fallback.c_str());

    const auto bad = std::count_if(frame.color.begin(), frame.color.end(), [](float v) { return !std::isfinite(v); });
    if (bad > 0) throw std::runtime_error(std::to_string(bad) + " NaN/Inf values in the rendered image; nothing written");
    const io::RunInfo run{ctx->device_name(), ctx->driver_info, ctx->validation->errors, ctx->validation->warnings, validate};
    if (run.validation_errors > 0)
        throw std::runtime_error(std::to_string(run.validation_errors) + " Vulkan validation errors; nothing written");

    write_color_exr(out.file("color.exr"), frame);
    if (render::is_deferred(method)) write_aov_exr(out.file("aov.exr"), frame.gbuffer);
    io::write_png_preview(out.file("color.png"), frame.width, frame.height, frame.color, exposure);
    io::write_json(out.file("scene.json"), io::scene_report(scene));
    io::write_json(out.file("timings.json"), io::timings_report(frame, run));
    out.commit();

    std::fprintf(stderr, "shadelab render: ");
    for (const render::PassTime& p : frame.passes) std::fprintf(stderr, "%s %.2f ms, ", p.name.c_str(), p.median_ms);
    std::fprintf(stderr, "total %.2f ms; wrote %s\n", frame.total.median_ms, flags.text("out").value_or("out").c_str());
    return 0;
}

}  // namespace app
