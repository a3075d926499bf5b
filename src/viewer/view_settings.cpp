#include "viewer/view_settings.h"

#include <algorithm>

#include "scene/lights.h"
#include "shared.h"
#include "viewer/keys.h"
#include "viewer/presenter.h"

namespace viewer {

ViewSettings::ViewSettings(const ViewerOptions& o)
    : scene(o.scene),
      method(o.method),
      fp16(o.gbuffer_fp16),
      view(o.view),  // the command checked that the method has it
      auto_exposure(!o.exposure),
      exposure(o.exposure.value_or(1.0)) {
    for (const scene::LightGenerator& g : scene.light_generators) light_count += g.count;
}

scene::Scene ViewSettings::budget_scene() const {
    scene::Scene s = scene;
    if (lights_changed) scene::replace_lights(s, light_count);
    return s;
}

OverlayControls ViewSettings::controls() const {
    OverlayControls c;
    c.method = int(method);
    c.view = view;
    for (int v = 0; v < VIEW_COUNT; ++v)
        if (Presenter::shows(v, method)) c.views.push_back({v, view_flag_name(v)});
    c.has_error = render::method_passes(method).light_cut;
    c.error = scene.tree_error;
    c.cutoff = scene.attenuation.cutoff;
    c.exposure = exposure;
    c.auto_exposure = auto_exposure;
    c.lights = light_count;  // the generated lights, as `set lights` and render --lights count them
    if (scene::has_moving_lights(scene)) c.lights_time = scene.time;
    c.lights_playing = lights_playing;
    return c;
}

void ViewSettings::set_method(render::Method m) {
    method = m;
    if (!Presenter::shows(view, method)) view = VIEW_LIT;  // a view the method lacks falls back to the lit image
}

Change ViewSettings::apply(const SettingEdit& e, std::string& message) {
    switch (e.setting) {
        case SettingEdit::Setting::method: set_method(render::Method(e.choice)); return Change::views;
        case SettingEdit::Setting::view:
            if (Presenter::shows(e.choice, method))
                view = e.choice;
            else
                message = "not changed: " + render::method_name(method) + " has no " + view_flag_name(e.choice) + " view";
            return Change::none;
        case SettingEdit::Setting::error: scene.tree_error = e.value; return Change::none;
        case SettingEdit::Setting::cutoff: scene.attenuation.cutoff = e.value; return Change::scene;
        case SettingEdit::Setting::exposure:
            auto_exposure = e.value == 0;
            if (!auto_exposure) exposure = e.value;
            return Change::none;
        case SettingEdit::Setting::lights:
            light_count = int(e.value);
            lights_changed = true;
            return Change::scene;
    }
    return Change::none;
}

std::optional<Change> ViewSettings::apply_key(int key, bool flying, std::string& message) {
    const auto chosen = std::find_if(render::methods().begin(), render::methods().end(),
                                     [&](const render::MethodInfo& m) { return key == m.viewer_key; });
    if (chosen != render::methods().end()) {  // GLFW's codes for digits are their ASCII characters
        set_method(chosen->method);
        if (method == render::Method::reference) message = "reference: the CPU model shades every frame (slow)";
        return Change::views;
    }
    const KeyBinding* binding = key_binding(key);
    if (!binding) return Change::none;
    switch (binding->action) {
        case KeyAction::next_view:
            do view = (view + 1) % VIEW_COUNT;
            while (!Presenter::shows(view, method));
            return Change::none;
        case KeyAction::auto_exposure:
            if (!flying) auto_exposure = !auto_exposure;
            return Change::none;
        case KeyAction::brighter:
        case KeyAction::darker:
            auto_exposure = false;
            exposure =
                binding->action == KeyAction::brighter ? std::min(exposure * 2.0, 1e6) : std::max(exposure / 2.0, 1e-6);
            return Change::none;
        case KeyAction::more_lights:
        case KeyAction::fewer_lights:
            light_count = binding->action == KeyAction::more_lights
                              ? std::min(std::max(light_count * 2, 1), int(scene::max_generated_lights))
                              : light_count / 2;
            lights_changed = true;
            return Change::scene;
        case KeyAction::longer_cutoff:
        case KeyAction::shorter_cutoff: {
            double& cutoff = scene.attenuation.cutoff;
            cutoff = binding->action == KeyAction::longer_cutoff ? (cutoff == 0 ? 1e-4 : std::min(cutoff * 10, 1.0))
                                                                 : (cutoff < 1e-6 ? 0 : cutoff / 10);
            return Change::scene;
        }
        case KeyAction::fog:
            scene.fog.enabled = !scene.fog.enabled;  // a frame parameter and a specialisation: nothing to remake
            return Change::none;
        case KeyAction::specular_model:
            scene.shading.specular = scene.shading.specular == scene::SpecularModel::phong
                                         ? scene::SpecularModel::blinn_phong
                                         : scene::SpecularModel::phong;
            return Change::none;
        case KeyAction::finer:
        case KeyAction::coarser:
            for (scene::Object& object : scene.objects)
                object.tessellation = std::clamp(
                    binding->action == KeyAction::finer ? object.tessellation * 2 : object.tessellation / 2, 1, 1024);
            return Change::scene;
        case KeyAction::gbuffer_precision: fp16 = !fp16; return Change::views;
        case KeyAction::overlay: overlay_shown = !overlay_shown; return Change::none;
        case KeyAction::play_pause:
            lights_playing = !lights_playing;
            message = !scene::has_moving_lights(scene) ? "the scene's lights do not move"
                      : lights_playing                 ? "lights moving"
                                                       : "lights paused";
            return Change::none;
        case KeyAction::fly:
        case KeyAction::reset_camera:
        case KeyAction::frame_scene:
        case KeyAction::screenshot:
        case KeyAction::quit: return std::nullopt;
    }
    return Change::none;
}

const char* view_name(int view) {
    static const char* names[VIEW_COUNT] = {"lit",       "position",    "normal",     "albedo",     "specular",
                                            "shininess", "evaluations", "efficiency", "difference", "error bound"};
    return names[view];
}

std::string view_flag_name(int view) {
    std::string name = view_name(view);
    std::replace(name.begin(), name.end(), ' ', '-');
    return name;
}

std::string view_names() {
    std::string names;
    for (int v = 0; v < VIEW_COUNT; ++v) names += (v ? ", " : "") + view_flag_name(v);
    return names;
}

std::optional<int> parse_view(const std::string& name) {
    for (int v = 0; v < VIEW_COUNT; ++v)
        if (name == view_flag_name(v)) return v;
    return std::nullopt;
}

bool has_view(int view, render::Method method) { return Presenter::shows(view, method); }

}  // namespace viewer
