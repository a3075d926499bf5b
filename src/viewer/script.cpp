#include "viewer/script.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <sstream>

#include "scene/bounded_read.h"
#include "viewer/keys.h"

namespace viewer {

std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& file) {
    std::vector<ScriptEvent> events;
    std::istringstream lines(text);
    std::string line;
    for (int number = 1; std::getline(lines, line); ++number) {
        line = line.substr(0, line.find('#'));
        std::istringstream words(line);
        std::string verb;
        ScriptEvent e;
        if (!(words >> e.frame)) {
            if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
            throw ScriptError(file + ":" + std::to_string(number) + ": expected a frame number first");
        }
        const auto fail = [&](const std::string& what) {
            return ScriptError(file + ":" + std::to_string(number) + ": " + what);
        };
        if (e.frame < 0 || e.frame > max_script_frame)
            throw fail("frame " + std::to_string(e.frame) + " is not in 0.." + std::to_string(max_script_frame));
        // A number within [-bound, bound] (NaN and infinities are not).
        const auto within = [](double v, double bound) { return v >= -bound && v <= bound; };
        if (!(words >> verb)) throw fail("expected an event after the frame number");
        const auto key = [&] {
            std::string name;
            if (!(words >> name)) throw fail("expected a key name");
            const std::optional<int> code = key_code(name);
            if (!code) throw fail("unknown key '" + name + "'");
            return *code;
        };
        if (verb == "key") {
            e.kind = ScriptEvent::Kind::key;
            e.key = key();
        } else if (verb == "hold") {
            e.kind = ScriptEvent::Kind::hold;
            e.key = key();
            if (!(words >> e.frames) || e.frames < 1 || e.frames > max_script_frame)
                throw fail("hold: expected a number of frames in 1.." + std::to_string(max_script_frame));
        } else if (verb == "drag") {
            e.kind = ScriptEvent::Kind::drag;
            std::string button, modifier;
            if (!(words >> button >> e.dx >> e.dy) || !within(e.dx, max_script_drag) || !within(e.dy, max_script_drag))
                throw fail("drag: expected left|middle DX DY, each of DX and DY in -1e5..1e5 pixels");
            if (button == "left")
                e.button = GLFW_MOUSE_BUTTON_LEFT;
            else if (button == "middle")
                e.button = GLFW_MOUSE_BUTTON_MIDDLE;
            else
                throw fail("drag: the button is left or middle, not '" + button + "'");
            if (words >> modifier) {
                if (modifier != "shift") throw fail("drag: the only modifier is shift");
                e.shift = true;
            }
        } else if (verb == "wheel") {
            e.kind = ScriptEvent::Kind::wheel;
            if (!(words >> e.dx) || !within(e.dx, max_script_wheel))
                throw fail("wheel: expected a number of steps in -1000..1000");
        } else if (verb == "resize") {
            e.kind = ScriptEvent::Kind::resize;
            if (!(words >> e.width >> e.height) || e.width < 0 || e.height < 0 || e.width > 16384 || e.height > 16384)
                throw fail("resize: expected WIDTH HEIGHT, each 0..16384");
        } else if (verb == "screenshot") {
            e.kind = ScriptEvent::Kind::screenshot;
            if (!(words >> e.path)) throw fail("screenshot: expected a folder");
        } else if (verb == "memory") {
            e.kind = ScriptEvent::Kind::memory;
        } else if (verb == "set") {
            e.kind = ScriptEvent::Kind::set;
            std::string name, value, why;
            if (!(words >> name >> value)) throw fail("set: expected NAME VALUE (" + setting_names() + ")");
            const std::optional<SettingEdit> edit = parse_setting_edit(name, value, why);
            if (!edit) throw fail("set " + why);
            e.edit = *edit;
        } else {
            throw fail("unknown event '" + verb + "' (key, hold, drag, wheel, resize, screenshot, memory, set)");
        }
        std::string extra;
        if (words >> extra) throw fail("unexpected '" + extra + "' at the end of the line");
        events.push_back(e);
    }
    std::stable_sort(events.begin(), events.end(),
                     [](const ScriptEvent& a, const ScriptEvent& b) { return a.frame < b.frame; });
    return events;
}

std::vector<ScriptEvent> load_script(const std::string& path) {
    const scene::BoundedRead file = scene::read_bounded(path, max_script_bytes);
    if (file.status == scene::BoundedRead::Status::too_large)
        throw ScriptError(path + ": is larger than the " + std::to_string(max_script_bytes >> 20) +
                          " MiB a script may have");
    if (file.status != scene::BoundedRead::Status::ok) throw ScriptError(path + ": cannot read the script");
    return parse_script(file.text, path);
}

}  // namespace viewer
