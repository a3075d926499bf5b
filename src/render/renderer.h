// Runs one shading method on one scene and hands back a Frame: images and per-pass timings.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "render/gbuffer_contents.h"
#include "render/method.h"
#include "render/specialisation.h"
#include "scene/prepared_scene.h"
#include "scene/scene.h"

namespace gpu {
struct Context;
struct TimestampQueries;
}  // namespace gpu

namespace render {

struct GpuScene;
struct ViewTargets;
struct FrameInputs;
class PresentationTarget;

struct PassTime {
    std::string name;  // gbuffer, lighting, reference, ...
    double median_ms = 0, min_ms = 0, max_ms = 0;
};
// The median (of an even count: the mean of the middle two), min and max of one pass's per-frame
// times; all 0 for none.
PassTime summarise(std::string name, std::vector<double> ms);

// What the lighting pass did, from its counters and the culling pass's lists.
struct LightingStats {
    std::uint64_t evaluated = 0;          // light–pixel evaluations
    std::uint64_t in_range = 0;           // of those, pairs where the pixel lies within the light's range
    std::uint64_t covered_pixels = 0;     // pixels with a surface
    int tiles = 0, covered_tiles = 0;     // covered: holding at least one surface pixel
    double mean_lights_per_tile = 0;      // lights a covered tile was shaded with (tiled method), over
    int max_lights_per_tile = 0;          // the tiles not shaded with every light
    int coarse_capacity = 0;              // lights a coarse tile's list holds
    int coarse_overflow_tiles = 0;        // coarse tiles reached by more: their tiles tested every light
    int coarse_list_tiles = 0;            // covered tiles that found the pool full: shaded with their
                                          // coarse tile's list
    int overflow_tiles = 0;               // covered tiles shaded with every light: the pool was full
                                          // and their coarse list had overflowed (deferred), or
                                          // their cut did not fit or hold, or E = 0 (deferred-tree)
    int own_cut_tiles = 0;                // deferred-tree, from OWN_CUT_MIN_LIGHTS point lights on:
                                          // covered tiles whose cut did not fit, where each pixel
                                          // took a cut of its own
    int continued_tiles = 0;              // tiled methods: tiles shaded past the first light range
                                          // (LIGHTS_PER_DISPATCH), whose pixels' lists ran on
    std::uint64_t own_cut_pixels = 0;     // deferred-tree: pixels that walked a cut of their own
    std::uint64_t own_cut_visits = 0;     // the nodes their walks visited
    std::uint64_t all_lights_pixels = 0;  // deferred-tree: pixels that could not prove their tile's
                                          // cut (below OWN_CUT_MIN_LIGHTS), or whose own cut did
                                          // not fit or hold: shaded with every light
    // deferred-tree: the proven relative error bound (error_bound), greatest and mean over the
    // covered pixels.
    double error_bound_max = 0, error_bound_mean = 0;
    std::uint64_t pool_entries = 0;  // lights the pool of all tiles' lists holds
    std::uint64_t pool_used = 0;     // entries the tiles took
};

struct RenderOptions {
    Method method = Method::deferred;
    int frames = 1;          // timed frames
    bool specialise = true;  // compile unused features out of the lighting pass
    // Untimed frames first: pipelines compile at their first use (lavapipe: at the first
    // dispatch), which would otherwise land in the first frame's timings.
    int warmup = 0;
    bool gbuffer_fp16 = false;  // positions and normals in RGBA16F instead of RGBA32F, where
                                // they fit (else fp32: Frame::gbuffer_fallback says why)
    // Lights the tiles' list pool holds (0: POOL_LIGHTS_PER_TILE per tile); tests set it to
    // exercise the tiles that find the pool full, and lists longer than the default allows.
    std::uint32_t pool_entries = 0;
    // The reference method only: area lights as their integrals (model/area_light.h), the limit
    // their samples converge to, instead of as their samples.
    bool area_integrals = false;
    // Lights that move: the scene at timed frame k's instant (k = 0 .. frames - 1), with as many
    // lights as the scene render() is given, which the warm-up frames show. Each timed frame
    // uploads its lights, and the light tree is refitted to them (the light_tree_build pass) or
    // rebuilt on the host (Frame::light_tree_host_build); the frame read back
    // is the last. Empty: the scene is still, uploaded once.
    std::function<scene::PreparedScene(int frame)> frame_scene;
};

struct Frame {
    Method method = Method::deferred;
    int width = 0, height = 0;
    int light_count = 0;          // lights uploaded (after the cutoff removed the negligible ones)
    int lights_below_cutoff = 0;  // lights removed: below the cutoff everywhere
    int frames = 0;               // timed frames
    bool specialised = true;
    bool gbuffer_fp16 = false;            // the precision used
    bool gbuffer_fp16_requested = false;  // RenderOptions::gbuffer_fp16
    std::string gbuffer_fallback;         // why fp16 was requested but fp32 used; "" otherwise
    int gbuffer_bytes_per_pixel = 0;      // 0 for the forward methods
    LightingStats stats;                  // GPU lighting methods only
    // The method whose passes shaded it: `method`, or where deferred-tree fell back, deferred's or
    // deferred-naive's, and why (render/tree_fallback.h); "" otherwise.
    Method shaded_as = Method::deferred;
    std::string tree_fallback;
    // The reference with RenderOptions::area_integrals: the greatest of the integrals' own error
    // estimates over the pixels, relative to the pixel (0 without area lights).
    bool area_integrals = false;
    double area_error = 0;
    // Host time of building the light tree: at upload, and in each timed frame where the lights
    // move (RenderOptions::frame_scene) and the GPU cannot refit it (LightTree::refittable); all 0
    // without a tree. The GPU's refit is the light_tree_build pass.
    PassTime light_tree_host_build;
    std::vector<float> color;  // RGBA linear radiance after fog; A = coverage
    // deferred-tree: per pixel, the proven bound of |tree - exact| / exact in every channel (0
    // where the pixel's sum is exact); empty for the other methods.
    std::vector<float> error_bound;
    GBufferContents gbuffer;       // empty vectors for the forward methods
    std::vector<PassTime> passes;  // in execution order
    PassTime total;                // first pass start to last pass end
};

class Renderer {
public:
    explicit Renderer(const gpu::Context& ctx);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Uploads `scene` (its lights as scene::prepare left them), renders it, and reads the last
    // frame back; the frame's lights_below_cutoff is the scene's.
    Frame render(const scene::PreparedScene& scene, const RenderOptions& options);

    // Records `targets.method`'s passes into `cmd`, a timestamp before the first (slot 0) and
    // after each (slot k + 1, pass_names order). `shading` as shading_specialisation gives it.
    // The barriers between passes are the frame's: each pass declares what it reads and writes
    // (its uses()), and gpu::hand_over records what that needs after whatever came before. So
    // targets.color(), the G-buffer and inputs.stats are left written, and whatever reads them
    // next (a readback copy, the viewer's presentation, the host) asks gpu::hand_over for the
    // state it needs. Frames recorded one after the other on one queue may share the targets:
    // each pass waits for the previous frame's reads.
    void record(VkCommandBuffer cmd, const GpuScene& scene, const ViewTargets& targets, const Specialisation& shading,
                const FrameInputs& inputs, gpu::TimestampQueries& timestamps);
    // The same, then the frame handed to its presentation target (render/presentation_target.h):
    // the host readback that render() uses, or the viewer's swapchain.
    void record(VkCommandBuffer cmd, const GpuScene& scene, const ViewTargets& targets, const Specialisation& shading,
                const FrameInputs& inputs, gpu::TimestampQueries& timestamps, PresentationTarget& to);

private:
    struct Passes;
    const gpu::Context& ctx_;
    std::unique_ptr<Passes> passes_;
};

}  // namespace render
