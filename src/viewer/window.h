// The viewer's window (GLFW) and what its callbacks saw since the last frame: keys pressed, held,
// the wheel and drags. The viewer takes these as its input once a frame and clears them; a script
// adds its events to the same fields.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>  // before GLFW: its Vulkan functions are declared then

#include <GLFW/glfw3.h>
#include <glm/glm.hpp>

namespace viewer {

struct Window {
    GLFWwindow* handle = nullptr;
    bool resized = false;
    std::vector<int> pressed;  // keys, in order
    std::set<int> held;
    double wheel = 0;
    glm::dvec2 cursor{0.0}, drag{0.0};  // drag: cursor motion with a button down since the last frame
    glm::dvec2 press_at{-1.0};          // where the last button press began
    int drag_button = -1;
    bool drag_shift = false;

    // Opens the window (`fullscreen`: on the primary monitor, at its mode's size). Throws with
    // GLFW's own words where it cannot.
    Window(int width, int height, const std::string& title, bool fullscreen);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    VkExtent2D framebuffer() const;
};

}  // namespace viewer
