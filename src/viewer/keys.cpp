#include "viewer/keys.h"

#include <GLFW/glfw3.h>

#include <algorithm>

#include "render/method.h"
#include "viewer/viewer.h"

namespace viewer {

const std::vector<KeyBinding>& key_bindings() {
    static const std::vector<KeyBinding> table = {
        {KeyAction::fly, "F", GLFW_KEY_F, -1, "fly mode (WASD, Q/E down/up, mouse look with the left button)"},
        {KeyAction::reset_camera, "R", GLFW_KEY_R, -1, "the scene's camera"},
        {KeyAction::frame_scene, "HOME", GLFW_KEY_HOME, -1, "frame the scene"},
        {KeyAction::next_view, "V", GLFW_KEY_V, -1,
         "the next of the method's views (difference: against deferred-naive; error-bound:\n"
         "     deferred-tree's proven bound):\n"
         "     " +
             view_names()},
        {KeyAction::auto_exposure, "E", GLFW_KEY_E, -1, "auto exposure on/off (in fly mode E moves up)"},
        {KeyAction::brighter, "PLUS", GLFW_KEY_EQUAL, GLFW_KEY_KP_ADD, "exposure x2"},
        {KeyAction::darker, "MINUS", GLFW_KEY_MINUS, GLFW_KEY_KP_SUBTRACT, "exposure /2"},
        {KeyAction::more_lights, "L", GLFW_KEY_L, -1, "lights x2 (from the scene's generators, same seed)"},
        {KeyAction::fewer_lights, "K", GLFW_KEY_K, -1, "lights /2"},
        {KeyAction::longer_cutoff, "C", GLFW_KEY_C, -1, "cutoff x10 (from 0: 1e-4)"},
        {KeyAction::shorter_cutoff, "X", GLFW_KEY_X, -1, "cutoff /10 (below 1e-6: 0)"},
        {KeyAction::fog, "G", GLFW_KEY_G, -1, "fog on/off"},
        {KeyAction::specular_model, "B", GLFW_KEY_B, -1, "Phong / Blinn-Phong"},
        {KeyAction::finer, "T", GLFW_KEY_T, -1, "tessellation x2"},
        {KeyAction::coarser, "Y", GLFW_KEY_Y, -1, "tessellation /2"},
        {KeyAction::gbuffer_precision, "H", GLFW_KEY_H, -1, "fp32 / fp16 G-buffer"},
        {KeyAction::screenshot, "P", GLFW_KEY_P, -1,
         "screenshot (the render output folder, in --screenshot DIR or shadelab-screenshot-N)"},
        {KeyAction::overlay, "F1", GLFW_KEY_F1, -1,
         "the overlay on/off (its settings header: method, view, E, cutoff, lights, exposure)"},
        {KeyAction::play_pause, "SPACE", GLFW_KEY_SPACE, -1,
         "pause / play the lights' motion (where the scene's generators move them)"},
        {KeyAction::quit, "ESCAPE", GLFW_KEY_ESCAPE, -1, "quit, at once even during a slow frame"},
    };
    return table;
}

const KeyBinding* key_binding(int key) {
    for (const KeyBinding& b : key_bindings())
        if (key == b.key || key == b.also) return &b;
    return nullptr;
}

std::optional<int> key_code(const std::string& name) {
    if (name.size() == 1 && ((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= '0' && name[0] <= '9')))
        return int(name[0]);  // GLFW's codes for letters and digits are their ASCII capitals
    for (const KeyBinding& b : key_bindings())
        if (name == b.name) return b.key;
    // Keys a script may hold that do nothing of their own here.
    if (name == "UP") return GLFW_KEY_UP;
    if (name == "DOWN") return GLFW_KEY_DOWN;
    return std::nullopt;
}

std::string key_help() {
    std::vector<render::MethodInfo> by_key(render::methods().begin(), render::methods().end());
    std::sort(by_key.begin(), by_key.end(), [](const auto& a, const auto& b) { return a.viewer_key < b.viewer_key; });
    std::string methods;
    for (const render::MethodInfo& m : by_key)
        methods += std::string(methods.empty() ? "" : ", ") + m.viewer_key + " " + std::string(m.name);
    std::string help =
        "  left drag: orbit; middle or shift + left drag: pan; wheel: dolly (fly: speed)\n"
        "  methods: " +
        methods +
        "\n"
        "     (reference: the CPU model, slow; deferred-tree: its bound with --error)\n";
    for (const KeyBinding& b : key_bindings()) help += "  " + b.name + ": " + b.help + "\n";
    return help;
}

}  // namespace viewer
