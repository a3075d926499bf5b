#include "viewer/setting_edit.h"

#include <cmath>
#include <cstdlib>

#include "render/method.h"
#include "scene/scene_budget.h"
#include "viewer/viewer.h"

namespace viewer {
namespace {

// The whole of `text` as a finite number, or none.
std::optional<double> number(const std::string& text) {
    if (text.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

}  // namespace

std::string setting_names() { return "method, view, error, cutoff, exposure, lights"; }

std::optional<SettingEdit> parse_setting_edit(const std::string& name, const std::string& value, std::string& why) {
    SettingEdit e;
    std::optional<double> v = number(value);
    const auto bounded = [&](SettingEdit::Setting s, double lo, double hi,
                             const char* bounds) -> std::optional<SettingEdit> {
        if (!v || *v < lo || *v > hi) {
            why = name + ": '" + value + "' is not a number in " + bounds;
            return std::nullopt;
        }
        e.setting = s;
        e.value = *v;
        return e;
    };
    if (name == "method") {
        const auto m = render::parse_method(value);
        if (!m) {
            why = "method: '" + value + "' is not one of " + render::method_names(", ");
            return std::nullopt;
        }
        e.setting = SettingEdit::Setting::method;
        e.choice = int(*m);
        return e;
    }
    if (name == "view") {
        const auto view = parse_view(value);
        if (!view) {
            why = "view: '" + value + "' is not one of " + view_names();
            return std::nullopt;
        }
        e.setting = SettingEdit::Setting::view;
        e.choice = *view;
        return e;
    }
    if (name == "error") return bounded(SettingEdit::Setting::error, 0.0, 1.0, "0..1");
    if (name == "cutoff") return bounded(SettingEdit::Setting::cutoff, 0.0, 1.0, "0..1");
    if (name == "exposure" && value == "auto") {
        e.setting = SettingEdit::Setting::exposure;
        e.value = 0;
        return e;
    }
    if (name == "exposure") return bounded(SettingEdit::Setting::exposure, 1e-6, 1e6, "1e-6..1e6 (or auto)");
    if (name == "lights") {
        if (v && *v != std::floor(*v)) v.reset();
        return bounded(SettingEdit::Setting::lights, 0.0, double(scene::max_generated_lights), "0..1000000, whole");
    }
    why = "unknown setting '" + name + "' (" + setting_names() + ")";
    return std::nullopt;
}

}  // namespace viewer
