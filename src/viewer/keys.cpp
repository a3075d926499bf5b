#include "viewer/keys.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <vector>

#include "render/method.h"
#include "viewer/viewer.h"

namespace viewer {

std::optional<int> key_code(const std::string& name) {
    if (name.size() == 1 && ((name[0] >= 'A' && name[0] <= 'Z') || (name[0] >= '0' && name[0] <= '9')))
        return int(name[0]);  // GLFW's codes for letters and digits are their ASCII capitals
    struct Named {
        const char* name;
        int code;
    };
    static constexpr Named named[] = {{"HOME", GLFW_KEY_HOME},     {"PLUS", GLFW_KEY_EQUAL},  {"MINUS", GLFW_KEY_MINUS},
                                      {"ESCAPE", GLFW_KEY_ESCAPE}, {"SPACE", GLFW_KEY_SPACE}, {"UP", GLFW_KEY_UP},
                                      {"DOWN", GLFW_KEY_DOWN},     {"F1", GLFW_KEY_F1}};
    for (const Named& n : named)
        if (name == n.name) return n.code;
    return std::nullopt;
}

std::string key_help() {
    std::vector<render::MethodInfo> by_key(render::methods().begin(), render::methods().end());
    std::sort(by_key.begin(), by_key.end(), [](const auto& a, const auto& b) { return a.viewer_key < b.viewer_key; });
    std::string methods;
    for (const render::MethodInfo& m : by_key)
        methods += std::string(methods.empty() ? "" : ", ") + m.viewer_key + " " + std::string(m.name);
    return "  left drag: orbit; middle or shift + left drag: pan; wheel: dolly (fly: speed)\n"
           "  F: fly mode (WASD, Q/E down/up, mouse look with the left button)\n"
           "  R: the scene's camera   HOME: frame the scene\n"
           "  methods: " +
           methods +
           "\n"
           "     (reference: the CPU model, slow; deferred-tree: its bound with --error)\n"
           "  V: the next of the method's views (difference: against deferred-naive; error-bound:\n"
           "     deferred-tree's proven bound):\n"
           "     " +
           view_names() +
           "\n"
           "  E: auto exposure on/off   PLUS/MINUS: exposure x2, /2\n"
           "  L/K: lights x2, /2 (from the scene's generators, same seed)   C/X: cutoff x10, /10\n"
           "  G: fog on/off   B: Phong / Blinn-Phong   T/Y: tessellation x2, /2   H: fp32 / fp16 G-buffer\n"
           "  P: screenshot (the render output folder, in --screenshot DIR or shadelab-screenshot-N)\n"
           "  F1: the overlay on/off (its settings header: method, view, E, cutoff, lights, exposure)\n"
           "  ESCAPE: quit, at once even during a slow frame\n";
}

}  // namespace viewer
