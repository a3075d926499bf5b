// Scripted input for the viewer (`shadelab view --script FILE`): the tests drive every key, drag,
// wheel, resize and screenshot through it, at given frame numbers. One event per line:
//   <frame> key <KEY>                    press and release KEY (names: viewer/keys.h)
//   <frame> hold <KEY> <frames>          hold KEY down for that many frames (fly mode moves)
//   <frame> drag <left|middle> <dx> <dy> [shift]   move the mouse by (dx, dy) pixels, button down
//   <frame> wheel <steps>
//   <frame> resize <width> <height>      the window's size (0 0 minimises it)
//   <frame> screenshot <DIR>             write the render output folder of the current view
//   <frame> memory                       print the resident memory (the tests watch it for leaks)
//   <frame> set <NAME> <VALUE>           a setting, as the overlay's widgets change it
//                                        (viewer/setting_edit.h: method, view, error, cutoff,
//                                        exposure, lights)
// '#' starts a comment. Frames count from 0. Every number is bounded (the limits below), and a
// script file may hold at most max_script_bytes.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "viewer/setting_edit.h"

namespace viewer {

struct ScriptEvent {
    enum class Kind { key, hold, drag, wheel, resize, screenshot, memory, set };
    int frame = 0;
    Kind kind = Kind::key;
    int key = 0;                // GLFW key code (key, hold)
    int frames = 0;             // hold
    int button = 0;             // GLFW mouse button (drag)
    bool shift = false;         // drag
    double dx = 0, dy = 0;      // drag; dx = steps for wheel
    int width = 0, height = 0;  // resize
    std::string path;           // screenshot
    SettingEdit edit;           // set
};

inline constexpr int max_script_frame = 10'000'000;  // frame numbers and hold lengths
inline constexpr double max_script_drag = 1e5;       // pixels a drag moves, each way
inline constexpr double max_script_wheel = 1000.0;   // wheel steps, each way
inline constexpr std::size_t max_script_bytes = 1 << 20;

struct ScriptError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Events in frame order. Throws ScriptError naming the file and line.
std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& file);
std::vector<ScriptEvent> load_script(const std::string& path);

}  // namespace viewer
