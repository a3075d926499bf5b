#include "viewer/viewer.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <utility>

#include <unistd.h>

#include "gpu/barriers.h"
#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/swapchain.h"
#include "gpu/vk_check.h"
#include "io/image_files.h"
#include "io/json_file.h"
#include "io/output_dir.h"
#include "io/render_output.h"
#include "render/lighting_pass.h"
#include "render/tree_fallback.h"
#include "render/view.h"
#include "scene/lights.h"
#include "scene/meshes.h"
#include "scene/prepared_scene.h"
#include "scene/scene_budget.h"
#include "shared.h"
#include "viewer/benchmark.h"
#include "viewer/camera_controller.h"
#include "viewer/frame_ring.h"
#include "viewer/heat_legend.h"
#include "viewer/keys.h"
#include "viewer/overlay.h"
#include "viewer/presenter.h"
#include "viewer/setting_edit.h"
#include "viewer/swapchain_target.h"
#include "viewer/view_limits.h"
#include "viewer/view_settings.h"
#include "viewer/window.h"

namespace viewer {
namespace {

constexpr uint32_t timestamp_slots = 8;

// This process's resident memory (Linux: /proc/self/statm), for the scripted leak checks.
double resident_mib() {
    long pages = 0, resident = 0;
    if (FILE* f = std::fopen("/proc/self/statm", "r")) {
        if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
        std::fclose(f);
    }
    return double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The q-quantile (0..1) of the last `count` values (nearest rank); 0 for none.
double recent_quantile(const std::vector<double>& values, size_t count, double q) {
    return quantile({values.end() - std::ptrdiff_t(std::min(count, values.size())), values.end()}, q);
}

// The targets and picture of one method at one size and precision.
struct ViewEntry {
    render::ViewTargets targets;
    Presenter::Picture picture;
    std::optional<render::ViewTargets> truth;  // deferred-naive's, made for the difference view
    gpu::Buffer reference_upload;              // reference: the CPU's image on its way to targets.lit
    int last_used = 0;                         // frame number
};

class Viewer {
public:
    explicit Viewer(const ViewerOptions& o);
    ~Viewer();
    int run();

private:
    void settings_changed(bool rebuild_scene, bool remake_views = true);
    void move_lights(FrameSlot& slot);
    void handle_key(int key) {
        change_settings([&] { return apply_key(key); });
    }
    Change apply_key(int key);
    void change_settings(const std::function<Change()>& apply);
    void apply_input(double seconds);
    void collect(FrameSlot& slot);
    bool while_waiting(const FrameSlot& slot);
    double expected_frame_ms(VkExtent2D extent) const;
    int finish();
    [[noreturn]] void close_during_frame();
    std::shared_ptr<ViewEntry> view_for(VkExtent2D extent);
    void draw_frame();
    std::shared_ptr<ViewEntry> frame_view(FrameSlot& slot, VkExtent2D& extent);
    void record_frame(FrameSlot& slot, ViewEntry& view, VkExtent2D extent, uint32_t index);
    void submit_frame(FrameSlot& slot, VkSemaphore rendered, const ViewEntry& view, VkExtent2D extent);
    void record_reference(FrameSlot& slot, ViewEntry& view, const scene::Scene& frame_scene);
    void screenshot(const std::string& dir);
    void write_screenshot(const std::string& dir);
    void recreate_swapchain();
    scene::Camera camera() const { return controller_.apply(settings_.scene.camera); }
    // The method whose passes run: another's where deferred-tree falls back (render/tree_fallback.h).
    render::TreeShading tree_shading() const { return render::tree_shading(settings_.method, gpu_scene_->scene()); }
    render::Method shading_method() const { return tree_shading().passes; }
    // The size the view renders at, full: the window's, or, where the window system kept a size
    // the budget refused, the last one accepted (blitted up to the window).
    VkExtent2D full_extent() const {
        const VkExtent2D w = swapchain_->extent();
        return w.width <= accepted_.width && w.height <= accepted_.height ? w : accepted_;
    }
    std::string title() const;

    ViewerOptions o_;
    ViewSettings settings_;  // what input set: the frames are made from these
    Window window_;
    std::unique_ptr<gpu::Context> ctx_;
    std::unique_ptr<gpu::Swapchain> swapchain_;
    std::unique_ptr<render::Renderer> renderer_;
    std::unique_ptr<Presenter> presenter_;
    std::unique_ptr<Overlay> overlay_;
    CameraController controller_;
    std::shared_ptr<render::GpuScene> gpu_scene_;
    std::map<std::pair<uint32_t, uint32_t>, std::shared_ptr<ViewEntry>> views_;  // by extent, this method and precision
    std::unique_ptr<FrameRing> ring_;
    // Whether the auto exposure has measured a lit frame yet: until then the picture is held black
    // (exposure 0), not shown at exposure 1, where a scene of many lights is white.
    bool exposure_measured_ = false;
    int frame_ = 0;
    int scale_ = 1;             // the view renders at 1/scale_ of the window while the camera moves
    double full_frame_ms_ = 0;  // GPU time of the last frame at full size (reference: CPU time too)
    double reference_ms_ = 0;   // the reference method's CPU shading, the last frame
    bool moving_ = false;
    bool minimised_ = false;
    VkExtent2D accepted_{};    // the last window size within the memory budget
    int rebases_ = 0;          // times the GPU origin was moved to the camera (view_limits.h)
    double lights_due_s_ = 0;  // the time the lights' motion has run since they were last moved
    int screenshots_ = 0;
    int failed_screenshots_ = 0;      // said when each failed; the exit status says it again
    std::string pending_screenshot_;  // written after the next frame, with what that frame presented
    struct Capture {
        gpu::Buffer picture, window;  // the swapchain image before and after the overlay (BGRA or RGBA)
        VkExtent2D extent{};
    };
    std::optional<Capture> capture_;
    void record_capture(VkCommandBuffer cmd, VkImage image, const gpu::Buffer& into, VkImageLayout layout,
                        VkPipelineStageFlags2 stage, VkAccessFlags2 access);
    OverlayText text_;
    std::vector<PanelEdit> panel_edits_;                       // made in the panel last frame, applied before the next
    std::vector<int> keys_pressed_;                            // since the last frame, for the panel's text fields
    std::vector<SettingEdit> script_edits_;                    // a script's `set` lines for this frame
    std::map<std::string, std::vector<double>> pass_history_;  // ms per pass, every finished frame
    std::vector<double> cpu_frame_ms_;  // wall time from one frame's start to the next's, every frame
    std::vector<double> gpu_frame_ms_;  // text_.frame_ms of every finished frame
    // The last finished frame of each method, for the next one's expected time.
    struct FinishedFrame {
        uint32_t lights = 0;
        uint64_t pixels = 0;
        double ms = 0;
    };
    std::map<render::Method, FinishedFrame> finished_;
    double progress_said_s_ = 0;  // how far into the frame waited for its progress was last shown
    // --benchmark: whether the run went its whole length, and its wall time after the warm-up.
    bool benchmark_done_ = false;
    double benchmark_wall_s_ = 0;
    std::set<std::array<uint32_t, 4>> slow_said_;  // method, lights, extent: a slow frame said on stderr
    glm::dvec3 bounds_lo_{0.0}, bounds_hi_{0.0};
};

Viewer::Viewer(const ViewerOptions& o)
    : o_(o),
      settings_(o),
      window_(o.scene.width, o.scene.height, "shadelab view", o.fullscreen),
      controller_(o.scene.camera) {
    uint32_t count = 0;
    const char** required = glfwGetRequiredInstanceExtensions(&count);
    if (!required) throw std::runtime_error("GLFW finds no Vulkan window-system support (install a Vulkan loader)");
    gpu::ContextOptions options{o.device, o.validate, std::vector<std::string>(required, required + count), nullptr};
    options.create_surface = [this](VkInstance instance) {
        VkSurfaceKHR surface = VK_NULL_HANDLE;
        VK_CHECK(glfwCreateWindowSurface(instance, window_.handle, nullptr, &surface));
        return surface;
    };
    ctx_ = gpu::create_context(options);
    VkExtent2D fb = window_.framebuffer();
    swapchain_ =
        std::make_unique<gpu::Swapchain>(*ctx_, VkExtent2D{std::max(fb.width, 1u), std::max(fb.height, 1u)}, o.vsync);
    accepted_ = swapchain_->extent();  // the command checked the scene's size against the budget
    if (o.fullscreen) {                // but not the monitor's
        const std::string problem = budget_problem(o.scene, accepted_, o.method, o.budget, "--fullscreen: the monitor");
        if (!problem.empty()) throw std::runtime_error(problem);
    }
    renderer_ = std::make_unique<render::Renderer>(*ctx_);
    presenter_ = std::make_unique<Presenter>(*ctx_);
    overlay_ = std::make_unique<Overlay>(*ctx_, window_.handle, *swapchain_);
    ring_ = std::make_unique<FrameRing>(*ctx_, timestamp_slots);
    bool first = true;
    for (const scene::Object& object : settings_.scene.objects)
        for (const glm::dvec3& p : scene::world_mesh(object).positions) {
            bounds_lo_ = first ? p : glm::min(bounds_lo_, p);
            bounds_hi_ = first ? p : glm::max(bounds_hi_, p);
            first = false;
        }
    settings_changed(true);
}

Viewer::~Viewer() {
    if (!ctx_) return;
    vkDeviceWaitIdle(ctx_->device);
    overlay_.reset();
    ring_.reset();
    views_.clear();
    gpu_scene_.reset();
    presenter_.reset();
    renderer_.reset();
    swapchain_.reset();
}

std::string Viewer::title() const {
    return settings_.scene.source + " - " + render::method_name(settings_.method) + " - " +
           std::to_string(gpu_scene_ ? gpu_scene_->lights.count : 0) + " lights";
}

// The scene's time ran on: its lights, and their tree, made again where they are now (the
// geometry stays); the copy that frames in flight still read is retired.
void Viewer::move_lights(FrameSlot& slot) {
    settings_.scene.time += std::exchange(lights_due_s_, 0.0);
    slot.retired.push_back(gpu_scene_);
    gpu_scene_ = std::make_shared<render::GpuScene>(
        render::with_lights(*ctx_, *gpu_scene_, scene::prepare(settings_.budget_scene())));
}

// A setting changed: the scene's copy on the GPU is remade where lights or geometry changed (or
// the camera flew far from its origin), relative to where the camera is now; the views where the
// method or precision changed. What frames in flight still use is retired.
void Viewer::settings_changed(bool rebuild_scene, bool remake_views) {
    FrameSlot& slot = ring_->slot(frame_);
    if (rebuild_scene) {
        if (gpu_scene_) slot.retired.push_back(gpu_scene_);
        gpu_scene_ = std::make_shared<render::GpuScene>(render::upload_scene(
            *ctx_, std::make_shared<const scene::PreparedScene>(scene::prepare(settings_.budget_scene())),
            camera().position));
    }
    if (render::method_passes(shading_method()).light_cut) render::add_light_tree(*ctx_, *gpu_scene_);
    if (!remake_views) return;
    for (auto& [extent, entry] : views_) slot.retired.push_back(entry);
    views_.clear();
}

std::shared_ptr<ViewEntry> Viewer::view_for(VkExtent2D extent) {
    auto& entry = views_[{extent.width, extent.height}];
    if (!entry) {
        // As render does: fp16 only where the scene's positions fit it, else fp32, said on screen.
        const std::string fp16_problem = settings_.fp16 ? render::fp16_gbuffer_problem(*gpu_scene_->geometry) : "";
        if (!fp16_problem.empty()) text_.message = "fp16 G-buffer: " + fp16_problem;
        const bool fp16 = settings_.fp16 && fp16_problem.empty();
        const auto precision = fp16 ? render::GBufferPrecision::fp16 : render::GBufferPrecision::fp32;
        if (settings_.method == render::Method::reference) {
            // The CPU shades (Renderer::render, as `render --method reference`); its image is uploaded
            // into an image the presentation reads like the lighting pass's output.
            render::ViewTargets t;
            t.method = settings_.method;
            t.extent = extent;
            t.precision = precision;
            t.lit = gpu::create_image(*ctx_, extent, render::lighting_output_format,
                                      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
            entry = std::make_shared<ViewEntry>(
                ViewEntry{std::move(t), presenter_->create_picture(extent), std::nullopt,
                          gpu::create_buffer(*ctx_, VkDeviceSize(extent.width) * extent.height * 16,
                                             VK_BUFFER_USAGE_TRANSFER_SRC_BIT, gpu::BufferMemory::staging)});
        } else {
            entry = std::make_shared<ViewEntry>(
                ViewEntry{render::create_view_targets(*ctx_, shading_method(), extent, precision, gpu_scene_->lights.count),
                          presenter_->create_picture(extent),
                          std::nullopt,
                          {}});
        }
    }
    // Two sizes are kept (full and reduced); the least recently used goes (earlier window sizes).
    entry->last_used = frame_;
    while (views_.size() > 2) {
        auto oldest = std::min_element(views_.begin(), views_.end(), [](const auto& a, const auto& b) {
            return a.second->last_used < b.second->last_used;
        });
        ring_->slot(frame_).retired.push_back(oldest->second);
        views_.erase(oldest);
    }
    return entry;
}

// A key or an edit that changes the scene or the method is undone when the result would not fit
// the memory budget (as render refuses it before opening the device): the window stays, the
// message says why.
void Viewer::change_settings(const std::function<Change()>& apply) {
    const ViewSettings before = settings_;
    text_.message.clear();
    const Change change = apply();
    if (change == Change::none) return;
    const std::string problem =
        budget_problem(settings_.budget_scene(), full_extent(), settings_.method, o_.budget, "the window");
    if (!problem.empty()) {
        settings_ = before;
        text_.message = "not changed: " + problem;
        std::fprintf(stderr, "shadelab view: %s\n", text_.message.c_str());
        return;
    }
    settings_changed(change == Change::scene);
}

// A key: a setting's (ViewSettings), or the camera's, a screenshot's or quit's.
Change Viewer::apply_key(int key) {
    if (const std::optional<Change> change = settings_.apply_key(key, controller_.flying(), text_.message)) return *change;
    switch (key_binding(key)->action) {
        case KeyAction::fly: controller_.set_flying(!controller_.flying()); break;
        case KeyAction::reset_camera: controller_.reset(settings_.scene.camera); break;
        case KeyAction::frame_scene: controller_.frame(bounds_lo_, bounds_hi_); break;
        case KeyAction::screenshot:
            pending_screenshot_ =
                o_.screenshot_dir.empty() ? "shadelab-screenshot-" + std::to_string(++screenshots_) : o_.screenshot_dir;
            break;
        case KeyAction::quit: glfwSetWindowShouldClose(window_.handle, GLFW_TRUE); break;
        default: break;  // the settings' keys, above
    }
    return Change::none;
}

// The camera from this frame's mouse and held keys; `seconds` of movement for the fly keys.
void Viewer::apply_input(double seconds) {
    const int height = int(std::max(swapchain_->extent().height, 1u));
    moving_ = false;
    // A drag is the panel's when it began over the panel, the wheel when the cursor is there: where
    // the panel was last drawn, not ImGui's hover state of the last frame (a slow frame's is stale).
    const bool scripted = !o_.script.empty();
    const bool drag_for_camera = scripted || !overlay_->over_panel(window_.press_at.x, window_.press_at.y);
    const bool wheel_for_camera = scripted || !overlay_->over_panel(window_.cursor.x, window_.cursor.y);
    if (drag_for_camera && window_.drag != glm::dvec2(0.0)) {
        moving_ = true;
        if (window_.drag_button == GLFW_MOUSE_BUTTON_MIDDLE || window_.drag_shift)
            controller_.pan(window_.drag.x, window_.drag.y, height);
        else if (controller_.flying())
            controller_.look(window_.drag.x, window_.drag.y, height);
        else
            controller_.orbit(window_.drag.x, window_.drag.y, height);
    }
    if (wheel_for_camera && window_.wheel != 0) {
        moving_ = true;
        controller_.dolly(window_.wheel);
    }
    window_.drag = glm::dvec2(0.0);
    window_.wheel = 0;
    if (controller_.flying()) {
        const auto axis = [&](int plus, int minus) {
            return (window_.held.count(plus) ? 1.0 : 0.0) - (window_.held.count(minus) ? 1.0 : 0.0);
        };
        const glm::dvec3 move(axis(GLFW_KEY_D, GLFW_KEY_A), axis(GLFW_KEY_E, GLFW_KEY_Q), axis(GLFW_KEY_W, GLFW_KEY_S));
        if (move != glm::dvec3(0.0)) {
            moving_ = true;
            controller_.fly(move, seconds);
        }
    }
}

// A finished frame's numbers: pass times, statistics, and the auto exposure for the frames to come.
void Viewer::collect(FrameSlot& slot) {
    if (!slot.pending) return;
    slot.pending = false;
    const std::vector<double> t = slot.timestamps->read_ms(uint32_t(slot.passes.size() + 2));
    const std::vector<double> each = gpu::intervals(t);  // the passes, then the presentation
    text_.passes_ms.clear();
    for (size_t p = 0; p < slot.passes.size(); ++p) text_.passes_ms.push_back({slot.passes[p], each[p]});
    text_.passes_ms.push_back({"present", each.back()});
    text_.frame_ms = t.back();
    if (slot.method == render::Method::reference) {
        text_.passes_ms.insert(text_.passes_ms.begin(), {"reference (CPU)", reference_ms_});
        text_.frame_ms += reference_ms_;
    }
    for (const auto& [name, ms] : text_.passes_ms) pass_history_[name].push_back(ms);
    gpu_frame_ms_.push_back(text_.frame_ms);
    if (slot.view != VIEW_DIFFERENCE)  // which renders deferred-naive as well
        finished_[slot.method] = {slot.lights, uint64_t(slot.extent.width) * slot.extent.height, text_.frame_ms};
    if (slot.extent.width == full_extent().width && slot.extent.height == full_extent().height)
        full_frame_ms_ = text_.frame_ms;

    const bool lit_view = slot.view == VIEW_LIT || slot.view >= VIEW_EVALUATIONS;  // present.comp wrote the samples
    if (settings_.auto_exposure && lit_view) {
        const auto* log_luminance = static_cast<const float*>(slot.log_luminance->mapped);
        double sum = 0;
        size_t samples = 0;
        for (size_t i = 0; i < size_t(Presenter::samples(slot.extent.width)) * Presenter::samples(slot.extent.height); ++i)
            if (log_luminance[i] < 1e30f) {
                sum += log_luminance[i];
                ++samples;
            }
        if (samples > 0) settings_.exposure = io::auto_exposure_from_log_mean(sum / double(samples), samples);
        exposure_measured_ = true;  // a picture without surface keeps the exposure it has
    }

    uint64_t evaluated = 0, in_range = 0, covered = 0;
    const bool lighting = render::method_passes(slot.method).lighting;
    const auto* stats = static_cast<const shared::TileStats*>(slot.inputs->stats.mapped);
    const VkExtent2D tiles = render::tile_grid(slot.extent);
    for (size_t i = 0; lighting && i < size_t(tiles.width) * tiles.height; ++i) {
        evaluated += stats[i].counts.x;
        in_range += stats[i].counts.y;
        covered += stats[i].counts.z;
    }
    char line[160];
    text_.lines.clear();
    std::snprintf(line, sizeof line, "view %s, %ux%u%s", view_name(slot.view), slot.extent.width, slot.extent.height,
                  slot.extent.width < full_extent().width ? " (reduced while moving)" : "");
    text_.lines.push_back(line);
    // The G-buffer's precision only where the method has one.
    const std::string gbuffer = render::is_deferred(slot.method) ? slot.fp16 ? ", G-buffer fp16" : ", G-buffer fp32" : "";
    std::snprintf(line, sizeof line, "%u lights, cutoff %g, %s, fog %s%s", gpu_scene_->lights.count,
                  settings_.scene.attenuation.cutoff,
                  settings_.scene.shading.specular == scene::SpecularModel::phong ? "Phong" : "Blinn-Phong",
                  settings_.scene.fog.enabled ? "on" : "off", gbuffer.c_str());
    text_.lines.push_back(line);
    // Where deferred-tree fell back to another method's passes (render/tree_fallback.h): which, and why.
    if (const render::TreeShading shading = tree_shading(); !shading.fallback.empty() && slot.method == shading.passes) {
        text_.lines.push_back("shaded by " + render::method_name(shading.passes) + "'s passes, exactly:");
        text_.lines.push_back("  " + shading.fallback);
    }
    text_.lines.push_back(ctx_->device_name());
    text_.lines.push_back(ctx_->driver_info);
    // Over the last 120 frames (two seconds at 60 Hz): the CPU's frame rate and the GPU's spread.
    const double cpu_ms = recent_quantile(cpu_frame_ms_, 120, 0.5);
    const std::vector<double>& gpu = gpu_frame_ms_;
    std::snprintf(line, sizeof line, "%.1f fps, CPU frame %.1f ms", cpu_ms > 0 ? 1000.0 / cpu_ms : 0.0, cpu_ms);
    text_.lines.push_back(line);
    std::snprintf(line, sizeof line, "GPU frame p50 %.1f, p95 %.1f, p99 %.1f ms", recent_quantile(gpu, 120, 0.5),
                  recent_quantile(gpu, 120, 0.95), recent_quantile(gpu, 120, 0.99));
    text_.lines.push_back(line);
    std::snprintf(line, sizeof line, "exposure %.4g%s", settings_.exposure, settings_.auto_exposure ? " (auto)" : "");
    text_.lines.push_back(line);
    text_.legend = heat_legend(slot.view, slot.lights, render::method_passes(slot.method).light_cut,
                               lighting ? stats : nullptr, size_t(tiles.width) * tiles.height);
    if (lighting && covered > 0) {
        std::snprintf(line, sizeof line, "%.1f evaluations per pixel, %.0f%% in range", double(evaluated) / double(covered),
                      evaluated ? 100.0 * double(in_range) / double(evaluated) : 0.0);
        text_.lines.push_back(line);
    }
    text_.title = title();
    char name[256];
    std::snprintf(name, sizeof name, "%s - frame %d: %.1f ms", title().c_str(), slot.number, text_.frame_ms);
    glfwSetWindowTitle(window_.handle, name);
}

void Viewer::recreate_swapchain() {
    VkExtent2D fb = window_.framebuffer();
    if (fb.width == 0 || fb.height == 0) {  // minimised: run() remakes it when the window is back
        minimised_ = true;
        return;
    }
    // A size whose targets would not fit the memory budget is refused, as a key that would pass
    // it is undone: the window goes back to the size it had. A window system that keeps the new
    // size anyway gets the view at the old size, scaled up (full_extent).
    if (fb.width != accepted_.width || fb.height != accepted_.height) {
        const std::string refused = resize_refusal(settings_.budget_scene(), accepted_, fb, settings_.method, o_.budget);
        if (refused.empty()) {
            accepted_ = fb;
        } else {
            text_.message = refused;
            std::fprintf(stderr, "shadelab view: %s\n", refused.c_str());
            glfwSetWindowSize(window_.handle, int(accepted_.width), int(accepted_.height));
            fb = window_.framebuffer();
        }
    }
    swapchain_->recreate(fb);
    overlay_->swapchain_recreated(*swapchain_);
    window_.resized = false;
}

// The view this frame renders into, at the window's size or, while the camera moves on a slow
// device, a reduced one (`extent`), and the slot's frame inputs for that size.
std::shared_ptr<ViewEntry> Viewer::frame_view(FrameSlot& slot, VkExtent2D& extent) {
    // While the camera moves on a slow device, a smaller view keeps input within a frame.
    scale_ = moving_ && full_frame_ms_ > 160 ? 4 : moving_ && full_frame_ms_ > 40 ? 2 : 1;
    const VkExtent2D full = full_extent();
    extent = {std::max(full.width / scale_, 1u), std::max(full.height / scale_, 1u)};
    const std::shared_ptr<ViewEntry> view = view_for(extent);
    if (!slot.inputs || slot.inputs_extent.width != extent.width || slot.inputs_extent.height != extent.height) {
        if (slot.inputs) slot.retired.push_back(std::shared_ptr<render::FrameInputs>(std::move(slot.inputs)));
        if (slot.truth_inputs) slot.retired.push_back(std::shared_ptr<render::FrameInputs>(std::move(slot.truth_inputs)));
        slot.inputs = std::make_unique<render::FrameInputs>(render::create_frame_inputs(*ctx_, extent));
        slot.truth_inputs = std::make_unique<render::FrameInputs>(render::create_frame_inputs(*ctx_, extent));
        if (slot.log_luminance) slot.retired.push_back(std::shared_ptr<gpu::Buffer>(std::move(slot.log_luminance)));
        slot.log_luminance = std::make_unique<gpu::Buffer>(presenter_->create_log_luminance(extent));
        slot.inputs_extent = extent;
    }
    if (settings_.view == VIEW_DIFFERENCE && !view->truth)
        view->truth = render::create_view_targets(*ctx_, render::Method::deferred_naive, extent, view->targets.precision,
                                                  gpu_scene_->lights.count);
    slot.retired.push_back(view);  // kept alive until this frame is done
    slot.retired.push_back(gpu_scene_);
    return view;
}

// The frame's commands, from the settings and the camera: the passes (the difference view's truth
// first), the presentation into swapchain image `index`, the overlay, and a screenshot's captures.
void Viewer::record_frame(FrameSlot& slot, ViewEntry& view, VkExtent2D extent, uint32_t index) {
    const bool difference = settings_.view == VIEW_DIFFERENCE;
    scene::Scene frame_scene = settings_.scene;
    frame_scene.camera = camera();
    frame_scene.width = int(extent.width);
    frame_scene.height = int(extent.height);
    render::write_frame_params(*slot.inputs, frame_scene, gpu_scene_->lights.count, gpu_scene_->origin);
    render::write_frame_params(*slot.truth_inputs, frame_scene, gpu_scene_->lights.count, gpu_scene_->origin);

    VK_CHECK(vkResetCommandBuffer(slot.cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(slot.cmd, &begin));
    const render::Specialisation shading = render::shading_specialisation(frame_scene, true);
    // The difference view's truth first: the frame's own passes then go straight to the window.
    if (difference)
        renderer_->record(slot.cmd, *gpu_scene_, *view.truth, shading, *slot.truth_inputs, *slot.truth_timestamps);
    slot.passes = settings_.method == render::Method::reference ? std::vector<std::string>{"upload"}
                                                                : render::pass_names(view.targets.method);
    slot.expected_ms = expected_frame_ms(extent);
    text_.slow.clear();
    if (slot.expected_ms > 1000) {
        char line[160];
        std::snprintf(line, sizeof line, "slow: about %.1f s a frame here, %u lights at %ux%u (K halves the lights)",
                      slot.expected_ms / 1000, gpu_scene_->lights.count, extent.width, extent.height);
        text_.slow = line;
    }
    PresentSettings present;
    present.view = settings_.view;
    if (settings_.view == VIEW_ERROR_BOUND && !render::method_passes(view.targets.method).light_cut) {
        present.view = VIEW_LIT;  // fallen back to exact lists or every light: no bound to show
        text_.message = "error bound: 0 (exact) here: " + tree_shading().fallback;
    }
    present.exposure = settings_.auto_exposure && !exposure_measured_ ? 0.0 : settings_.exposure;
    present.heat_top = std::max(1u, gpu_scene_->lights.count);
    present.position_scale = 1.0 / std::max(glm::length(bounds_hi_ - bounds_lo_), 1e-6);
    for (const scene::Object& object : settings_.scene.objects)
        present.max_shininess = std::max(present.max_shininess, object.material.shininess);
    const VkImage image = swapchain_->images()[index];
    const VkExtent2D window = swapchain_->extent();
    SwapchainTarget window_target(*presenter_, present, view.picture, *slot.log_luminance,
                                  difference ? &*view.truth : nullptr, image, window);
    if (settings_.method == render::Method::reference) {
        record_reference(slot, view, frame_scene);
        window_target.record(slot.cmd, {view.targets, *slot.inputs});
    } else {
        renderer_->record(slot.cmd, *gpu_scene_, view.targets, shading, *slot.inputs, *slot.timestamps, window_target);
        // Refitted to these lights in this frame, which the later frames follow on the queue.
        if (render::method_passes(view.targets.method).tree_build) gpu_scene_->tree_refit = false;
    }
    // A screenshot also keeps what the window shows: the picture, then the picture with the overlay.
    const bool capturing = !pending_screenshot_.empty() && swapchain_->readable();
    if (capturing) {
        const VkDeviceSize bytes = VkDeviceSize(window.width) * window.height * 4;
        capture_ = Capture{gpu::create_buffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::BufferMemory::readback),
                           gpu::create_buffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::BufferMemory::readback),
                           window};
        record_capture(slot.cmd, image, capture_->picture, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    }
    text_.waiting_for = ring_->slot(frame_ + 1).pending ? ring_->slot(frame_ + 1).number : frame_;
    overlay_->record(slot.cmd, index, window, text_, settings_.controls(), keys_pressed_, panel_edits_,
                     settings_.overlay_shown);
    // The presentation's time: the tone map, the copy to the window and the overlay.
    slot.timestamps->write(slot.cmd, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, uint32_t(slot.passes.size() + 1));
    if (capturing)
        record_capture(slot.cmd, image, capture_->window, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                       VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
    VK_CHECK(vkEndCommandBuffer(slot.cmd));
}

// Submits the slot's commands, after the image is acquired and signalling `rendered` for its
// presentation, and records what the frame was for collect().
void Viewer::submit_frame(FrameSlot& slot, VkSemaphore rendered, const ViewEntry& view, VkExtent2D extent) {
    VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait.semaphore = slot.acquired;
    wait.stageMask = VK_PIPELINE_STAGE_2_BLIT_BIT;  // the passes run before the image is needed
    VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal.semaphore = rendered;
    // After every command, the last layout transition (to PRESENT_SRC) included: presentation reads the image.
    signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmd{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd.commandBuffer = slot.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = 1;
    submit.pWaitSemaphoreInfos = &wait;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd;
    submit.signalSemaphoreInfoCount = 1;
    submit.pSignalSemaphoreInfos = &signal;
    VK_CHECK(vkResetFences(ctx_->device, 1, &slot.fence));
    VK_CHECK(vkQueueSubmit2(ctx_->queue, 1, &submit, slot.fence));
    slot.pending = true;
    slot.number = frame_;
    slot.submitted = std::chrono::steady_clock::now();
    slot.lights = gpu_scene_->lights.count;
    slot.method = view.targets.method;
    slot.extent = extent;
    slot.view = settings_.view;
    slot.fp16 = view.targets.precision == render::GBufferPrecision::fp16;
}

void Viewer::draw_frame() {
    FrameSlot& slot = ring_->slot(frame_);
    progress_said_s_ = 0;
    if (!ring_->wait(slot, [&] { return while_waiting(slot); })) return;  // closed meanwhile
    collect(slot);
    slot.retired.clear();

    uint32_t index = 0;
    if (!swapchain_->acquire(slot.acquired, index)) {
        recreate_swapchain();
        return;
    }
    const VkSemaphore rendered = ring_->rendered(index, swapchain_->images().size());

    // Flown far from the origin the GPU's coordinates are relative to: made again about the camera.
    if (needs_rebase(camera(), gpu_scene_->origin)) {
        ++rebases_;
        settings_changed(true, settings_.fp16);  // the fp16 G-buffer's check (its positions' reach) is the origin's
    }
    if (lights_due_s_ > 0) move_lights(slot);

    VkExtent2D extent{};
    const std::shared_ptr<ViewEntry> view = frame_view(slot, extent);
    record_frame(slot, *view, extent, index);
    submit_frame(slot, rendered, *view, extent);
    // Presentation may block until the frame is done (lavapipe's does): a frame expected to be slow,
    // or not yet estimated, is waited for here first, the window answering meanwhile.
    progress_said_s_ = 0;
    if ((slot.expected_ms == 0 || slot.expected_ms > 100) && !ring_->wait(slot, [&] { return while_waiting(slot); }))
        return;  // closed meanwhile
    const bool presented = swapchain_->present(index, rendered);
    if (!pending_screenshot_.empty()) {
        screenshot(pending_screenshot_);
        pending_screenshot_.clear();
    }
    if (!presented || window_.resized) recreate_swapchain();
}

// Copies `image` (in `layout`, last written at `stage` with `access`) into `into`, and puts it back.
void Viewer::record_capture(VkCommandBuffer cmd, VkImage image, const gpu::Buffer& into, VkImageLayout layout,
                            VkPipelineStageFlags2 stage, VkAccessFlags2 access) {
    gpu::transition_images(cmd, {{image, VK_IMAGE_ASPECT_COLOR_BIT, stage, VK_PIPELINE_STAGE_2_COPY_BIT, access,
                                  VK_ACCESS_2_TRANSFER_READ_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL}});
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {capture_->extent.width, capture_->extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, into.buffer, 1, &region);
    gpu::buffer_barrier(cmd, into.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    gpu::transition_images(cmd, {{image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, stage,
                                  VK_ACCESS_2_TRANSFER_READ_BIT, access, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout}});
}

// The reference method: the CPU model shades the frame now (seconds at full size; while the camera
// moves the view is smaller), and `slot.cmd` uploads the image where the presentation reads it.
void Viewer::record_reference(FrameSlot& slot, ViewEntry& view, const scene::Scene& frame_scene) {
    scene::PreparedScene s = *gpu_scene_->prepared;  // the lights the other methods shade
    s.set_view(frame_scene.camera, frame_scene.width, frame_scene.height);
    const render::Frame frame = renderer_->render(s, {render::Method::reference, 1, true, 0, settings_.fp16});
    std::memcpy(view.reference_upload.mapped, frame.color.data(), frame.color.size() * sizeof(float));
    reference_ms_ = frame.passes.back().median_ms;

    slot.timestamps->reset(slot.cmd);
    slot.timestamps->write(slot.cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 0);
    const gpu::Image& image = *view.targets.lit;
    gpu::hand_over(slot.cmd, {{&image, gpu::use::copy_write, true}});
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {image.extent.width, image.extent.height, 1};
    vkCmdCopyBufferToImage(slot.cmd, view.reference_upload.buffer, image.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                           &region);
    slot.timestamps->write(slot.cmd, VK_PIPELINE_STAGE_2_COPY_BIT, 1);
}

// The render output folder of the current view, rendered by the same Renderer::render that
// `shadelab render` runs (so `render --scene DIR/scene.json` gives the same image).
void Viewer::screenshot(const std::string& dir) {
    try {
        write_screenshot(dir);
    } catch (const std::exception& e) {  // a folder that cannot be written: say so, keep the window
        capture_.reset();
        text_.message = std::string("screenshot failed: ") + e.what();
        std::fprintf(stderr, "shadelab view: screenshot failed: %s\n", e.what());
        ++failed_screenshots_;
        if (!o_.script.empty()) throw;  // scripted runs (the tests) stop at once
    }
}

void Viewer::write_screenshot(const std::string& dir) {
    VK_CHECK(vkDeviceWaitIdle(ctx_->device));
    scene::Scene s = settings_.budget_scene();
    s.camera = camera();
    const VkExtent2D full = full_extent();
    s.width = int(full.width);
    s.height = int(full.height);
    std::vector<std::string> names = io::render_output_names;
    names.insert(names.end(), {"presented.png", "window.png"});
    io::OutputDir out(dir, names);
    if (capture_) {
        // What the window showed, as RGB bytes: presented.png the picture, window.png with the overlay.
        const bool bgra = swapchain_->format() == VK_FORMAT_B8G8R8A8_UNORM;
        for (const auto& [name, buffer] :
             {std::pair{"presented.png", &capture_->picture}, std::pair{"window.png", &capture_->window}}) {
            const auto* texels = static_cast<const uint8_t*>(buffer->mapped);
            std::vector<uint8_t> rgb(size_t(capture_->extent.width) * capture_->extent.height * 3);
            for (size_t i = 0; i < rgb.size() / 3; ++i)
                for (int c = 0; c < 3; ++c) rgb[3 * i + c] = texels[4 * i + (bgra ? 2 - c : c)];
            io::write_png_rgb8(out.file(name), int(capture_->extent.width), int(capture_->extent.height), rgb);
        }
        capture_.reset();
    }
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame frame = renderer_->render(prepared, {settings_.method, 1, true, 0, settings_.fp16});
    io::write_render_output(out, prepared, frame, io::run_info(*ctx_, o_.validate),
                            settings_.auto_exposure ? io::auto_exposure(frame.color) : settings_.exposure);
    text_.message = "wrote " + dir;
    std::fprintf(stderr, "shadelab view: wrote %s\n", dir.c_str());
}

// While `slot`'s frame is on the GPU: the window's events are taken (keys and drags wait for the
// next frame; Escape and the close button end the wait at once), and a frame slower than a second
// says how far it has come, in the window's title and once on stderr.
bool Viewer::while_waiting(const FrameSlot& slot) {
    glfwPollEvents();
    if (std::find(window_.pressed.begin(), window_.pressed.end(), GLFW_KEY_ESCAPE) != window_.pressed.end())
        glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
    if (glfwWindowShouldClose(window_.handle)) return false;
    const double on_gpu = std::chrono::duration<double>(std::chrono::steady_clock::now() - slot.submitted).count();
    if (on_gpu < 1.0 || on_gpu < progress_said_s_ + 0.5) return true;
    char line[160];
    if (slot.expected_ms > 0)
        std::snprintf(line, sizeof line, "frame %d on the GPU for %.1f s of about %.1f s", slot.number, on_gpu,
                      slot.expected_ms / 1000);
    else
        std::snprintf(line, sizeof line, "frame %d on the GPU for %.1f s", slot.number, on_gpu);
    // On stderr once for each setting that makes a slow frame, not for every frame that follows.
    if (progress_said_s_ == 0 &&
        slow_said_.insert({uint32_t(slot.method), slot.lights, slot.extent.width, slot.extent.height}).second)
        std::fprintf(stderr, "shadelab view: %s; Escape closes the window\n", line);
    progress_said_s_ = on_gpu;
    glfwSetWindowTitle(window_.handle, (title() + " - " + line).c_str());
    return true;
}

// The frame about to be recorded: the method's last finished frame, its time scaled by the light
// count and the pixels now (the light evaluations grow with both); 0 before the method has finished
// a frame. An estimate to warn with: a tiled method's lists change with the view.
double Viewer::expected_frame_ms(VkExtent2D extent) const {
    const auto it = finished_.find(shading_method());
    if (it == finished_.end() || it->second.lights == 0 || it->second.pixels == 0) return 0;
    const FinishedFrame& last = it->second;
    return last.ms * (double(gpu_scene_->lights.count) / double(last.lights)) *
           (double(extent.width) * double(extent.height) / double(last.pixels));
}

// Closed while a frame is still on the GPU: its work cannot be called back, and tearing the device
// down would wait for it (a minute, on a heavy frame). The window goes at once, the summary is
// said, and the process ends without the teardown, as a killed one would: the driver frees what
// it held.
void Viewer::close_during_frame() {
    glfwHideWindow(window_.handle);
    int running = 0;
    double oldest_s = 0;
    for (FrameSlot& s : *ring_) {
        if (vkGetFenceStatus(ctx_->device, s.fence) == VK_SUCCESS) {
            collect(s);
        } else {
            ++running;
            oldest_s =
                std::max(oldest_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - s.submitted).count());
        }
    }
    if (!pending_screenshot_.empty()) {
        std::fprintf(stderr, "shadelab view: screenshot %s not written: the window closed during a frame\n",
                     pending_screenshot_.c_str());
        ++failed_screenshots_;
    }
    const int status = finish();
    std::fprintf(stderr,
                 "shadelab view: closed with %d frame%s still on the GPU (submitted %.1f s ago): not waiting for %s\n",
                 running, running == 1 ? "" : "s", oldest_s, running == 1 ? "it" : "them");
    std::fflush(nullptr);
    std::_Exit(status);
}

int Viewer::run() {
    const auto start = std::chrono::steady_clock::now();
    auto last = start, measured_from = start;
    size_t next_event = 0;
    std::map<int, int> held_until;  // scripted holds: key -> last frame held
    for (; !glfwWindowShouldClose(window_.handle) && (o_.frames == 0 || frame_ < o_.frames); ++frame_) {
        glfwPollEvents();
        // Scripted input: at fixed steps of 1/60 s, so that a script gives the same camera anywhere.
        const bool scripted = !o_.script.empty();
        for (; next_event < o_.script.size() && o_.script[next_event].frame <= frame_; ++next_event) {
            const ScriptEvent& e = o_.script[next_event];
            switch (e.kind) {
                case ScriptEvent::Kind::key: window_.pressed.push_back(e.key); break;
                case ScriptEvent::Kind::hold:
                    window_.held.insert(e.key);
                    held_until[e.key] = frame_ + e.frames - 1;
                    break;
                case ScriptEvent::Kind::drag:
                    window_.drag += glm::dvec2(e.dx, e.dy);
                    window_.drag_button = e.button;
                    window_.drag_shift = e.shift;
                    break;
                case ScriptEvent::Kind::wheel: window_.wheel += e.dx; break;
                case ScriptEvent::Kind::resize:
                    if (e.width == 0 || e.height == 0) {
                        glfwIconifyWindow(window_.handle);
                    } else {
                        glfwRestoreWindow(window_.handle);
                        glfwSetWindowSize(window_.handle, e.width, e.height);
                    }
                    break;
                case ScriptEvent::Kind::screenshot: pending_screenshot_ = e.path; break;
                case ScriptEvent::Kind::memory:
                    std::fprintf(stderr, "shadelab view: frame %d: resident %.1f MiB\n", frame_, resident_mib());
                    break;
                case ScriptEvent::Kind::set: script_edits_.push_back(e.edit); break;
            }
        }
        // --frames with --screenshot: the last frame's view is written.
        if (o_.frames > 0 && frame_ == o_.frames - 1 && !o_.screenshot_dir.empty()) pending_screenshot_ = o_.screenshot_dir;
        const std::vector<int> pressed = std::move(window_.pressed);
        window_.pressed.clear();
        keys_pressed_ = pressed;
        // While a text field of the panel is typed into, the keys are its (Escape leaves the field).
        for (int key : pressed)
            if (scripted || !overlay_->wants_keyboard()) handle_key(key);
        for (const auto& [name, value] : std::exchange(panel_edits_, {})) {
            std::string why;
            if (const std::optional<SettingEdit> edit = parse_setting_edit(name, value, why))
                change_settings([&] { return settings_.apply(*edit, text_.message); });
            else
                text_.message = "not changed: " + why;
        }
        for (const SettingEdit& edit : std::exchange(script_edits_, {}))
            change_settings([&] { return settings_.apply(edit, text_.message); });
        const auto now = std::chrono::steady_clock::now();
        if (frame_ > 0) cpu_frame_ms_.push_back(std::chrono::duration<double, std::milli>(now - last).count());
        const double seconds = scripted ? 1.0 / 60.0 : std::min(std::chrono::duration<double>(now - last).count(), 0.25);
        last = now;
        if (o_.benchmark_s > 0) {
            // The fixed path: the camera where the run's elapsed share puts it, whatever the input.
            const double t = std::chrono::duration<double>(now - start).count();
            if (frame_ == int(benchmark_warmup_frames)) measured_from = now;
            if (t >= o_.benchmark_s && frame_ > int(benchmark_warmup_frames)) {
                benchmark_done_ = true;
                break;
            }
            constexpr int height = 720;  // any: the orbit's pixels are in units of it
            controller_.reset(settings_.scene.camera);
            controller_.orbit(benchmark_orbit_pixels(t / o_.benchmark_s, height), 0, height);
        } else {
            apply_input(seconds);
        }
        // The lights' motion runs with the frames' time (a script's: 1/60 s a frame), unless paused.
        if (settings_.lights_playing && scene::has_moving_lights(settings_.scene)) lights_due_s_ += seconds;
        for (auto it = held_until.begin(); it != held_until.end();)
            if (it->second <= frame_) {
                window_.held.erase(it->first);
                it = held_until.erase(it);
            } else {
                ++it;
            }

        // Minimised (0x0): nothing to draw into. Wait for events, without a zero-sized swapchain.
        const VkExtent2D fb = window_.framebuffer();
        if (fb.width == 0 || fb.height == 0 || glfwGetWindowAttrib(window_.handle, GLFW_ICONIFIED)) {
            minimised_ = true;
            if (!scripted) glfwWaitEventsTimeout(0.1);
            continue;
        }
        if (minimised_ || window_.resized) {
            minimised_ = false;
            recreate_swapchain();
        }
        draw_frame();
    }
    if (!ring_->idle_within(0.25)) close_during_frame();
    VK_CHECK(vkDeviceWaitIdle(ctx_->device));
    for (FrameSlot& s : *ring_) collect(s);
    benchmark_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - measured_from).count();
    if (!pending_screenshot_.empty()) screenshot(pending_screenshot_);  // the last frame was not drawn (minimised)
    return finish();
}

// The session's summary on stderr; the exit status.
int Viewer::finish() {
    // The medians of the frames shown (the first, which compiles the pipelines, left out): what the
    // presentation adds to the passes that `render` times.
    std::string summary;
    for (const auto& [name, all] : pass_history_) {
        const std::vector<double> ms(all.begin() + (all.size() > 1 ? 1 : 0), all.end());
        char item[96];
        std::snprintf(item, sizeof item, "%s%s %.2f ms", summary.empty() ? "" : ", ", name.c_str(), quantile(ms, 0.5));
        summary += item;
    }
    if (!summary.empty()) std::fprintf(stderr, "shadelab view: %d frames, median per pass: %s\n", frame_, summary.c_str());
    if (cpu_frame_ms_.size() > 1 && gpu_frame_ms_.size() > 1) {
        // The first frame (compiling the pipelines) left out, as above.
        const std::vector<double> gpu(gpu_frame_ms_.begin() + 1, gpu_frame_ms_.end());
        const double cpu_ms = recent_quantile(cpu_frame_ms_, cpu_frame_ms_.size(), 0.5);
        std::fprintf(stderr,
                     "shadelab view: frame (GPU) p50 %.2f, p95 %.2f, p99 %.2f ms; CPU frame p50 %.2f ms (%.1f fps)\n",
                     recent_quantile(gpu, gpu.size(), 0.5), recent_quantile(gpu, gpu.size(), 0.95),
                     recent_quantile(gpu, gpu.size(), 0.99), cpu_ms, cpu_ms > 0 ? 1000.0 / cpu_ms : 0.0);
    }
    if (rebases_ > 0)
        std::fprintf(stderr,
                     "shadelab view: the scene was uploaded again about the camera %d times, flown far from its origin\n",
                     rebases_);
    bool benchmark_failed = false;
    if (o_.benchmark_s > 0 && !benchmark_done_) {
        std::fprintf(stderr, "shadelab view: the benchmark was closed before its %g s: %s not written\n", o_.benchmark_s,
                     o_.benchmark_out.c_str());
        benchmark_failed = true;
    } else if (o_.benchmark_s > 0) {
        BenchmarkRun b;
        b.seconds = o_.benchmark_s;
        b.wall_s = benchmark_wall_s_;
        b.scene = settings_.scene.source;
        b.method = render::method_name(settings_.method);
        b.device = ctx_->device_name();
        b.driver = ctx_->driver_info;
        b.lights = gpu_scene_->lights.count;
        b.width = full_extent().width;
        b.height = full_extent().height;
        b.vsync = o_.vsync;
        b.overlay = settings_.overlay_shown;
        b.gpu_frame_ms = gpu_frame_ms_;
        b.cpu_frame_ms = cpu_frame_ms_;
        b.pass_ms = pass_history_;
        const nlohmann::json result = benchmark_json(b);
        io::write_json(o_.benchmark_out, result);
        std::fprintf(stderr, "shadelab view: %s; wrote %s\n", benchmark_line(result).c_str(), o_.benchmark_out.c_str());
    }
    const int errors = ctx_->validation->errors;
    if (errors > 0) std::fprintf(stderr, "shadelab view: %d Vulkan validation errors\n", errors);
    return errors > 0 || failed_screenshots_ > 0 || benchmark_failed ? 1 : 0;
}

}  // namespace

bool has_display() {
    const char* x = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x && *x) || (wayland && *wayland);
}

int run_viewer(const ViewerOptions& options) {
    Viewer viewer(options);
    return viewer.run();
}

}  // namespace viewer
