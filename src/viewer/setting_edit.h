// A change of one setting by name, as the overlay's widgets and a script's `set` line make it: the
// viewer applies both through the same checks as its keys (the memory budget, the method's views).
#pragma once

#include <optional>
#include <string>

namespace viewer {

struct SettingEdit {
    enum class Setting { method, view, error, cutoff, exposure, lights };
    Setting setting = Setting::method;
    int choice = 0;    // method: render::Method; view: VIEW_*
    double value = 0;  // error (E), cutoff, exposure (0: automatic), lights
};

// The names a script uses: "method", "view", "error", "cutoff", "exposure", "lights".
std::string setting_names();

// The edit `name VALUE` asks for (a method or view by its name; exposure a number or auto); none,
// with `why` said, for an unknown name or a value out of its bounds: error and cutoff 0..1,
// exposure 1e-6..1e6, lights a whole number 0..1000000.
std::optional<SettingEdit> parse_setting_edit(const std::string& name, const std::string& value, std::string& why);

}  // namespace viewer
