// The viewer's overlay (Dear ImGui 1.86, Debian's libimgui-dev with its GLFW and Vulkan backends):
// method, settings, per-pass GPU times with a rolling graph, drawn over the swapchain image.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "viewer/heat_legend.h"

struct GLFWwindow;

namespace gpu {
struct Context;
class Swapchain;
}  // namespace gpu

namespace viewer {

// What the overlay shows, filled by the viewer each frame.
struct OverlayText {
    std::string title;                                      // scene, method
    std::vector<std::string> lines;                         // settings and statistics
    std::vector<std::pair<std::string, double>> passes_ms;  // per pass, the last finished frame
    double frame_ms = 0;                                    // GPU time of that frame, every pass
    int waiting_for = 0;                                    // the frame whose times come next
    std::string message;                                    // the last action's note (e.g. a screenshot's folder)
    std::string slow;                                       // a warning: this frame is expected to take seconds
    std::optional<HeatLegend> legend;                       // for a heat map view
};

// What the panel's widgets show: the viewer's settings now, and the views the method has.
struct OverlayControls {
    int method = 0;                                  // render::Method
    int view = 0;                                    // VIEW_*
    std::vector<std::pair<int, std::string>> views;  // the method's: VIEW_*, the name a script uses
    bool has_error = false;                          // deferred-tree: E
    double error = 0, cutoff = 0, exposure = 1;
    bool auto_exposure = true;
    int lights = 0;                     // made by the scene's generators (render --lights N); its own lights apart
    std::optional<double> lights_time;  // the scene's time, where its lights move
    bool lights_playing = true;
};

// An edit made in the panel, as a script's `set NAME VALUE` says it (viewer/setting_edit.h): the
// viewer checks and applies both the same way.
using PanelEdit = std::pair<std::string, std::string>;

class Overlay {
public:
    // Installs ImGui's GLFW callbacks after the viewer's own (it chains them).
    Overlay(const gpu::Context& ctx, GLFWwindow* window, const gpu::Swapchain& swapchain);
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    void swapchain_recreated(const gpu::Swapchain& swapchain);  // after Swapchain::recreate
    // Whether window pixel (x, y) lies on the panel where it was last drawn (false while hidden).
    bool over_panel(double x, double y) const;
    bool wants_keyboard() const;  // a text field of the panel is being typed into: keys are its
    // Records the overlay over swapchain image `index` (in TRANSFER_DST_OPTIMAL), leaving it in
    // PRESENT_SRC_KHR: the panel (nothing where `shown` is false, F1), its text scaled with the
    // window's height, and kept inside the window whatever its size. The widgets show `controls`;
    // what the user changed in them since the last frame goes to `edits`. `pressed`: the keys
    // pressed since the last frame (GLFW codes), which the panel sees as down in this one.
    void record(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent, const OverlayText& text,
                const OverlayControls& controls, const std::vector<int>& pressed, std::vector<PanelEdit>& edits,
                bool shown);

private:
    void create_framebuffers(const gpu::Swapchain& swapchain);
    void destroy_framebuffers();
    const gpu::Context& ctx_;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    VkRenderPass render_pass_ = VK_NULL_HANDLE;
    std::vector<VkFramebuffer> framebuffers_;
    std::deque<float> history_;      // frame ms, the last 240 frames
    float panel_[4] = {0, 0, 0, 0};  // the panel's last rectangle: x0, y0, x1, y1 (empty when hidden)
};

}  // namespace viewer
