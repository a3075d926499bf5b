// `shadelab view`: a GLFW window onto the same passes that `render` and `bench` run
// (render::Renderer::record), presented through a swapchain, with a camera to fly, live switching
// of methods, settings and views, an overlay of per-pass GPU times, and screenshots that write
// the render output contract.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "render/method.h"
#include "scene/scene.h"
#include "scene/scene_budget.h"
#include "viewer/script.h"

namespace viewer {

struct ViewerOptions {
    scene::Scene scene;  // as loaded: generators not yet expanded
    render::Method method = render::Method::deferred;
    bool gbuffer_fp16 = false;
    bool vsync = true;
    bool validate = false;
    std::string device;
    std::optional<double> exposure;  // none: auto exposure
    int view = 0;                    // VIEW_* (shaders/shared.h): the view shown first; 0 the lit image
    bool fullscreen = false;         // on the primary monitor, at its video mode's size
    int frames = 0;                  // 0: until the window is closed
    std::string screenshot_dir;      // P writes here (numbered when empty); with --frames, the last frame too
    std::vector<ScriptEvent> script;
    double benchmark_s = 0;      // > 0: --benchmark, this long on a fixed camera path (viewer/benchmark.h)
    std::string benchmark_out;   // where the benchmark's frame times go (JSON)
    scene::MemoryBudget budget;  // what a change of lights, tessellation or method may use
};

// The views by the names the overlay shows them under (a space as '-': "error-bound"), and the
// view of a name; none for an unknown one.
std::string view_names();
std::optional<int> parse_view(const std::string& name);
// Whether `method` has the view (the G-buffer views need a G-buffer, the statistics a lighting
// pass, the error bound deferred-tree).
bool has_view(int view, render::Method method);

// Runs the window until it is closed (or `frames` have been shown). Throws on errors; the caller
// checks for a display first (has_display). Closed while a frame is on the GPU that does not end
// within a quarter of a second, it ends the process itself once its summary is said (std::_Exit),
// rather than wait for that frame.
int run_viewer(const ViewerOptions& options);

// Whether a window system is there to open a window on (DISPLAY or WAYLAND_DISPLAY).
bool has_display();

}  // namespace viewer
