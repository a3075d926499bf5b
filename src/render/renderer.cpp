#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "render/culling_pass.h"
#include "render/forward_pass.h"
#include "render/frame_params.h"
#include "render/gbuffer_pass.h"
#include "render/light_cut_pass.h"
#include "render/light_tree_refit_pass.h"
#include "render/lighting_pass.h"
#include "render/readback_target.h"
#include "render/reference_shading.h"
#include "render/tree_fallback.h"
#include "render/view.h"
#include "scene/camera.h"
#include "scene/scene_budget.h"
#include "shared.h"

namespace render {

PassTime summarise(std::string name, std::vector<double> ms) {
    if (ms.empty()) return {std::move(name), 0.0, 0.0, 0.0};
    std::sort(ms.begin(), ms.end());
    const size_t n = ms.size();
    const double median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
    return {std::move(name), median, ms.front(), ms.back()};
}

namespace {

// Surface pixels per tile.
std::vector<uint32_t> covered_pixels_per_tile(const GBufferContents& g, VkExtent2D tiles) {
    std::vector<uint32_t> covered(size_t(tiles.width) * tiles.height, 0);
    for (int y = 0; y < g.height; ++y)
        for (int x = 0; x < g.width; ++x)
            if (g.position[size_t(y) * g.width + x].w != 0.0f) ++covered[(y / TILE_SIZE) * tiles.width + x / TILE_SIZE];
    return covered;
}

// `lists`: the tile lists where the method fills them, whose copies `readback` holds; `culled`: by
// the culling pass (which has coarse lists).
LightingStats read_stats(const gpu::Buffer& stats, const std::vector<uint32_t>& covered, const TileLists* lists,
                         bool culled, const ReadbackTarget& readback) {
    LightingStats out;
    const size_t tile_count = covered.size();
    out.tiles = int(tile_count);
    const auto* per_tile = static_cast<const shared::TileStats*>(stats.mapped);
    const std::vector<shared::TileList> listed = lists ? readback.tile_lists() : std::vector<shared::TileList>{};
    if (lists) {
        out.pool_entries = lists->pool_entries;
        out.pool_used = readback.pool_used();
    }
    if (lists && culled) {
        out.coarse_capacity = TILE_LIGHT_CAPACITY;
        const std::vector<uint32_t> coarse = readback.coarse_counts();
        out.coarse_overflow_tiles =
            int(std::count_if(coarse.begin(), coarse.end(), [](uint32_t n) { return n > TILE_LIGHT_CAPACITY; }));
    }
    double listed_sum = 0;
    for (size_t t = 0; t < tile_count; ++t) {
        out.evaluated += per_tile[t].counts.x;
        out.in_range += per_tile[t].counts.y;
        out.all_lights_pixels += per_tile[t].counts.w;
        out.own_cut_pixels += per_tile[t].own_cut_pixels;
        out.own_cut_visits += per_tile[t].own_cut_visits;
        out.continued_tiles += int(per_tile[t].continued);
        if (covered[t] == 0) continue;
        out.covered_pixels += covered[t];
        ++out.covered_tiles;
        if (listed.empty()) continue;
        const glm::uvec4 list = listed[t].list;
        if (list.z == TILE_LIST_ALL) {
            ++out.overflow_tiles;
        } else if (list.z == TILE_LIST_TREE) {
            ++out.own_cut_tiles;
        } else {
            out.coarse_list_tiles += list.z == TILE_LIST_COARSE ? 1 : 0;
            out.max_lights_per_tile = std::max(out.max_lights_per_tile, int(list.y));
            listed_sum += list.y;
        }
    }
    const int counted = out.covered_tiles - out.overflow_tiles - out.own_cut_tiles;
    out.mean_lights_per_tile = counted > 0 ? listed_sum / counted : 0.0;
    return out;
}

// The greatest and mean error bound over the covered pixels; a bound that is not a finite number
// >= 0 is reported as infinite, so that no check can pass it.
void summarise_error_bound(const std::vector<float>& bound, const GBufferContents& g, LightingStats& stats) {
    double sum = 0;
    size_t covered = 0;
    for (size_t i = 0; i < bound.size(); ++i) {
        if (g.position[i].w == 0.0f) continue;
        const double b = std::isfinite(bound[i]) && bound[i] >= 0.0f ? bound[i] : HUGE_VAL;
        stats.error_bound_max = std::max(stats.error_bound_max, b);
        sum += b;
        ++covered;
    }
    stats.error_bound_mean = covered ? sum / double(covered) : 0.0;
}

}  // namespace

struct Renderer::Passes {
    GBufferPass gbuffer;
    CullingPass culling;
    LightTreeRefitPass tree_refit;
    LightCutPass light_cut;
    LightingPass lighting;
    ForwardPass forward;
};

Renderer::Renderer(const gpu::Context& ctx)
    : ctx_(ctx),
      passes_(std::make_unique<Passes>(Passes{GBufferPass(ctx), CullingPass(ctx), LightTreeRefitPass(ctx),
                                              LightCutPass(ctx), LightingPass(ctx), ForwardPass(ctx)})) {}

Renderer::~Renderer() = default;

void Renderer::record(VkCommandBuffer cmd, const GpuScene& g, const ViewTargets& t, const Specialisation& shading,
                      const FrameInputs& inputs, gpu::TimestampQueries& timestamps) {
    const MethodPasses m = method_passes(t.method);
    Specialisation spec = shading;
    spec[SPEC_TILED] = uses_tile_lists(t.method);
    spec[SPEC_FORWARD_MODE] = m.forward_mode >= 0 ? uint32_t(m.forward_mode) : FORWARD_PHONG;
    const glm::vec4 empty(glm::vec3(g.scene().fog.enabled ? g.scene().fog.color : g.scene().background), 0.0f);

    // Timestamps mark the boundaries: slot 0 before the first pass, slot k + 1 when pass k's last
    // stage has finished, so a pass's time never includes the tail of the one before it (which a
    // start timestamp at TOP_OF_PIPE would, on a GPU that overlaps).
    timestamps.reset(cmd);
    uint32_t slot = 0;
    timestamps.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, slot++);
    const auto timed = [&](VkPipelineStageFlags2 end_stage, auto&& record_pass) {
        record_pass();
        timestamps.write(cmd, end_stage, slot++);
    };
    // Each pass gets what it declares handed over (gpu::hand_over), from wherever the pass
    // before it, or the previous frame's consumers, left it: no pass assumes what comes next.
    if (m.gbuffer)
        timed(VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT, [&] {
            gpu::hand_over(cmd, GBufferPass::uses(*t.gbuffer));
            passes_->gbuffer.record(cmd, *t.gbuffer, *g.geometry, inputs.params);
        });
    if (m.culling)
        timed(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, [&] {
            gpu::hand_over(cmd, CullingPass::uses(*t.gbuffer, *t.lists));
            passes_->culling.record(cmd, *t.gbuffer, g.lights, inputs.params, *t.lists);
        });
    if (m.light_cut && !g.tree)
        throw std::logic_error("deferred-tree recorded without the scene's light tree (add_light_tree)");
    // The walks read the tree, which the light_tree_build pass may have written this frame.
    const auto reading_tree = [&](gpu::PassUses uses) {
        if (m.light_cut) uses.buffers.push_back({&g.tree->buffer, gpu::use::compute_read});
        return uses;
    };
    if (m.tree_build)
        timed(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, [&] {
            if (!g.tree_refit) return;  // the tree holds these lights already: nothing to build
            gpu::hand_over(cmd, LightTreeRefitPass::uses(*g.tree));
            passes_->tree_refit.record(cmd, *g.tree, g.lights);
        });
    if (m.light_cut)
        timed(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, [&] {
            gpu::hand_over(cmd, reading_tree(LightCutPass::uses(*t.gbuffer, *t.lists)));
            passes_->light_cut.record(cmd, *t.gbuffer, *g.tree, g.lights, inputs.params, *t.lists);
        });
    if (m.lighting)
        timed(VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, [&] {
            gpu::hand_over(cmd, reading_tree(LightingPass::uses(*t.gbuffer, *t.lists, inputs.stats, inputs.continued,
                                                                *t.lit, *t.error_bound)));
            passes_->lighting.record(cmd, spec, *t.gbuffer, g.lights, inputs.params, *t.lists,
                                     m.light_cut ? &*g.tree : nullptr, inputs.stats, inputs.continued, *t.lit,
                                     *t.error_bound);
        });
    if (m.forward_mode >= 0)
        timed(VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT, [&] {
            gpu::hand_over(cmd, ForwardPass::uses(*t.forward));
            passes_->forward.record(cmd, spec, *t.forward, *g.geometry, g.lights, inputs.params, empty);
        });
}

void Renderer::record(VkCommandBuffer cmd, const GpuScene& scene, const ViewTargets& targets, const Specialisation& shading,
                      const FrameInputs& inputs, gpu::TimestampQueries& timestamps, PresentationTarget& to) {
    record(cmd, scene, targets, shading, inputs, timestamps);
    to.record(cmd, {targets, inputs});
}

Frame Renderer::render(const scene::PreparedScene& prepared, const RenderOptions& options) {
    const scene::Scene& input = prepared.scene();
    if (options.frames < 1) throw std::invalid_argument("frames must be >= 1");
    const VkExtent2D extent{uint32_t(input.width), uint32_t(input.height)};
    const size_t pixels = size_t(extent.width) * extent.height;
    // The commands check the size with the other input, before the device opens; this keeps
    // library callers within the same documented limit.
    scene::check_image_size(input.width, input.height, input.source + ": image");
    // The passes that shade it: another method's, where deferred-tree falls back.
    const TreeShading shading_passes = tree_shading(options.method, input);
    const std::string& fallback = shading_passes.fallback;
    const Method method = shading_passes.passes;
    const MethodPasses m = method_passes(method);

    // `prepared` outlives this call: the scene on the GPU points at it instead of copying it (an
    // aliasing pointer that owns nothing).
    GpuScene g = upload_scene(ctx_, std::shared_ptr<const scene::PreparedScene>(std::shared_ptr<void>(), &prepared),
                              input.camera.position);
    if (m.light_cut) add_light_tree(ctx_, g);
    const scene::Scene& s = g.scene();  // size, camera, shading: what moving lights leave as they are
    // fp16 saturates silently beyond its range: decided here, before anything is rendered.
    const std::string fp16_problem = m.gbuffer && options.gbuffer_fp16 ? fp16_gbuffer_problem(*g.geometry) : "";
    const GBufferPrecision precision =
        options.gbuffer_fp16 && fp16_problem.empty() ? GBufferPrecision::fp16 : GBufferPrecision::fp32;
    const ViewTargets targets = create_view_targets(ctx_, method, extent, precision, g.lights.count, options.pool_entries);
    FrameInputs inputs = create_frame_inputs(ctx_, extent);
    write_frame_params(inputs, s, g.lights.count, g.origin);
    const Specialisation shading = shading_specialisation(s, options.specialise);

    ReadbackTarget readback(ctx_, targets);  // the last frame's images go to the host

    const std::vector<std::string> names = pass_names(method);
    gpu::CommandRunner runner(ctx_);
    gpu::TimestampQueries timestamps(ctx_, uint32_t(names.size() + 1));
    std::vector<std::vector<double>> pass_ms(names.size());
    std::vector<double> total_ms;
    const int warmup = std::max(options.warmup, 0);
    std::vector<double> build_ms;  // the host's builds: at upload, and where moved lights could not be refitted
    if (g.tree) build_ms.push_back(g.tree->build_ms);
    for (int f = 0; f < warmup + options.frames; ++f) {
        if (f >= warmup && options.frame_scene) {
            // The previous frame is done (submit_and_wait): its buffers can go.
            const std::shared_ptr<LightTree> before = g.tree;
            scene::PreparedScene next = options.frame_scene(f - warmup);
            g.prepared.reset();  // the last frame's lights go before the next ones are uploaded
            g = with_lights(ctx_, g, std::move(next));
            if (g.tree && g.tree != before) build_ms.push_back(g.tree->build_ms);
        }
        VkCommandBuffer cmd = runner.begin();
        if (f == warmup + options.frames - 1)
            record(cmd, g, targets, shading, inputs, timestamps, readback);
        else
            record(cmd, g, targets, shading, inputs, timestamps);
        runner.submit_and_wait();
        if (f < warmup) continue;
        const std::vector<double> t = timestamps.read_ms(uint32_t(names.size() + 1));
        const std::vector<double> each = gpu::intervals(t);
        for (size_t p = 0; p < names.size(); ++p) pass_ms[p].push_back(each[p]);
        total_ms.push_back(t.back());
    }

    Frame frame;
    frame.method = options.method;
    frame.shaded_as = method;
    frame.tree_fallback = fallback;
    frame.width = s.width;
    frame.height = s.height;
    frame.light_count = int(g.lights.count);
    frame.lights_below_cutoff = prepared.lights_below_cutoff();
    frame.light_tree_host_build = summarise("light_tree_host_build", build_ms);
    frame.frames = options.frames;
    frame.specialised = options.specialise;
    frame.gbuffer_fp16 = precision == GBufferPrecision::fp16;
    frame.gbuffer_fp16_requested = options.gbuffer_fp16;
    frame.gbuffer_fallback = fp16_problem;
    frame.gbuffer.width = s.width;
    frame.gbuffer.height = s.height;
    frame.gbuffer.origin = g.origin;
    if (targets.gbuffer) {
        frame.gbuffer.position = readback.position();
        frame.gbuffer.normal = readback.normal();
        frame.gbuffer_bytes_per_pixel = gbuffer_bytes_per_pixel(precision);
        frame.gbuffer.albedo = readback.albedo();
        frame.gbuffer.specular = readback.specular();
    }
    // A still scene's tree was built at upload: its light_tree_build pass did nothing, and is no pass
    // of the frame (a refit ran only where the lights moved and the GPU could refit the tree).
    const bool refitted = options.frame_scene && g.tree && g.tree->refittable;
    for (size_t p = 0; p < names.size(); ++p)
        if (names[p] != "light_tree_build" || refitted) frame.passes.push_back(summarise(names[p], pass_ms[p]));
    frame.total = summarise("total", total_ms);
    frame.color.resize(pixels * 4);
    if (targets.color()) {
        frame.color = readback.color();
        if (m.lighting)
            frame.stats = read_stats(inputs.stats, covered_pixels_per_tile(frame.gbuffer, targets.lists->tiles),
                                     uses_tile_lists(method) ? &*targets.lists : nullptr, m.culling, readback);
        frame.error_bound = readback.error_bound();
        // The culled lists' sums and every light's are exact: a proven bound of 0 at every pixel.
        if (!fallback.empty()) frame.error_bound.assign(pixels, 0.0f);
        summarise_error_bound(frame.error_bound, frame.gbuffer, frame.stats);
    } else {
        // The CPU model runs once: its wall time is reported as the "reference" pass.
        const auto start = std::chrono::steady_clock::now();
        frame.area_integrals = options.area_integrals;
        const std::vector<glm::dvec4> shaded = options.area_integrals
                                                   ? shade_reference_integrals(frame.gbuffer, prepared, frame.area_error)
                                                   : shade_reference(frame.gbuffer, g.scene());  // the last frame's lights
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        for (size_t i = 0; i < pixels; ++i)
            for (int c = 0; c < 4; ++c) frame.color[4 * i + c] = float(shaded[i][c]);
        frame.passes.push_back({"reference", ms, ms, ms});
        frame.total.median_ms += ms;
        frame.total.min_ms += ms;
        frame.total.max_ms += ms;
    }
    return frame;
}

}  // namespace render
