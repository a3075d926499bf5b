#include "io/render_output.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "io/image_files.h"
#include "io/json_file.h"

namespace io {

const std::vector<std::string> render_output_names = {"color.exr", "aov.exr", "color.png", "scene.json", "timings.json"};

namespace {

std::vector<ExrChannel> planar(const std::vector<glm::vec4>& pixels, const std::vector<std::string>& names) {
    std::vector<ExrChannel> channels;
    for (size_t c = 0; c < names.size(); ++c) {
        ExrChannel ch{names[c], {}};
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
    write_exr(path, f.width, f.height, planar(pixels, {"R", "G", "B", "A"}));
}

// The G-buffer's layers, and deferred-tree's error_bound (its proven relative error per pixel).
void write_aov_exr(const std::string& path, const render::GBufferContents& g, const std::vector<float>& error_bound) {
    std::vector<glm::vec4> world(g.position.size());  // the contract's P is world space
    for (size_t i = 0; i < world.size(); ++i) world[i] = glm::vec4(glm::vec3(g.world_position(i)), g.position[i].w);
    auto channels = planar(world, {"P.X", "P.Y", "P.Z", "A"});
    for (auto&& c : planar(g.normal, {"N.X", "N.Y", "N.Z", "shininess"})) channels.push_back(std::move(c));
    for (auto&& c : planar(g.albedo, {"albedo.R", "albedo.G", "albedo.B"})) channels.push_back(std::move(c));
    for (auto&& c : planar(g.specular, {"specular.R", "specular.G", "specular.B"})) channels.push_back(std::move(c));
    if (!error_bound.empty()) channels.push_back({"error_bound", error_bound});
    write_exr(path, g.width, g.height, channels);
}

}  // namespace

render::RunInfo run_info(const gpu::Context& ctx, bool validated) {
    return {ctx.device_name(), ctx.driver_info, ctx.validation->errors, ctx.validation->warnings, validated};
}

double png_exposure(const render::Frame& frame, std::optional<double> exposure) {
    return exposure ? *exposure : auto_exposure(frame.color);
}

void write_render_output(OutputDir& out, const scene::PreparedScene& prepared, const render::Frame& frame,
                         const render::RunInfo& run, double exposure, const render::SampledCheck* sampled) {
    const scene::Scene& scene = prepared.scene();
    const auto bad = std::count_if(frame.color.begin(), frame.color.end(), [](float v) { return !std::isfinite(v); });
    if (bad > 0)
        throw std::runtime_error(scene.source + ": " + std::to_string(bad) +
                                 " NaN/Inf values in the rendered image; nothing written");
    if (run.validation_errors > 0)
        throw std::runtime_error(std::to_string(run.validation_errors) + " Vulkan validation errors; nothing written");
    write_color_exr(out.file("color.exr"), frame);
    if (render::is_deferred(frame.method)) write_aov_exr(out.file("aov.exr"), frame.gbuffer, frame.error_bound);
    write_png_preview(out.file("color.png"), frame.width, frame.height, frame.color, exposure);
    write_json(out.file("scene.json"), render::scene_report(prepared, exposure));
    write_json(out.file("timings.json"), render::timings_report(frame, run, exposure, sampled));
    out.commit();
}

}  // namespace io
