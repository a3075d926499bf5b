// What the viewer shows, as its keys, its panel and scripts set it: input becomes these settings
// here, and the viewer makes its frames from them. Each change says what it leaves stale.
#pragma once

#include <optional>
#include <string>

#include "render/method.h"
#include "scene/scene.h"
#include "viewer/overlay.h"
#include "viewer/setting_edit.h"
#include "viewer/viewer.h"

namespace viewer {

// What a change of the settings leaves stale: nothing, the views (method, precision), or the
// scene's copy on the GPU too (lights, cutoff, tessellation).
enum class Change { none, views, scene };

struct ViewSettings {
    scene::Scene scene;           // camera base, shading, lights, tessellation, E and cutoff
    int light_count = 0;          // generated lights, as the scene's generators make them
    bool lights_changed = false;  // by a key or an edit: then scene::replace_lights(light_count), as render --lights N
    render::Method method;
    bool fp16;
    int view;  // VIEW_*, one the method has (has_view)
    bool auto_exposure;
    double exposure;
    bool overlay_shown = true;   // F1
    bool lights_playing = true;  // SPACE: the scene's time runs, moving the generators' lights

    explicit ViewSettings(const ViewerOptions& o);

    // The settings as render would get them (the memory budget's question).
    scene::Scene budget_scene() const;
    // What the panel's widgets show.
    OverlayControls controls() const;
    // A setting by name, from the panel or a script (already within its bounds: setting_edit.h);
    // `message` says why where it changed nothing.
    Change apply(const SettingEdit& edit, std::string& message);
    // A key that changes a setting (a method's, the views', exposure, lights, cutoff, fog, the
    // specular model, tessellation, precision, the overlay), with `message` for the screen; none
    // for the keys that are not a setting's (the camera's, a screenshot, quit: the viewer's).
    // `flying`: the camera flies, and the auto-exposure key moves it up instead.
    std::optional<Change> apply_key(int key, bool flying, std::string& message);

private:
    void set_method(render::Method m);
};

// A view's name as the overlay shows it ("error bound"), and as flags and scripts give it
// ("error-bound").
const char* view_name(int view);
std::string view_flag_name(int view);

}  // namespace viewer
