// The viewer's keys: one table of what each does and what --help says of it, and the names a
// script gives keys by. ViewSettings::apply_key carries out the settings' actions; the viewer the
// camera's, a screenshot's and quit's.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace viewer {

enum class KeyAction {
    next_view,
    fly,
    reset_camera,
    frame_scene,
    auto_exposure,
    brighter,
    darker,
    more_lights,
    fewer_lights,
    longer_cutoff,
    shorter_cutoff,
    fog,
    specular_model,
    finer,
    coarser,
    gbuffer_precision,
    screenshot,
    overlay,
    play_pause,
    quit
};

struct KeyBinding {
    KeyAction action;
    std::string name;  // as --help and a script name it
    int key;           // GLFW code
    int also;          // a second code that does the same (the keypad's + and -), or -1
    std::string help;
};

// Every key but the methods' (render/method.h's viewer_key) and the fly keys held down (WASD,
// Q/E, in fly mode), in --help's order.
const std::vector<KeyBinding>& key_bindings();
// The binding of a GLFW code; null for a method's key or one that does nothing.
const KeyBinding* key_binding(int key);

// GLFW key code of a name ("W", "1", "HOME", "PLUS", ...); nullopt for an unknown name.
std::optional<int> key_code(const std::string& name);

// --help's key lines: the mouse, the methods (from render/method.h), then key_bindings().
std::string key_help();

}  // namespace viewer
