#include "viewer/window.h"

#include <algorithm>
#include <stdexcept>

namespace viewer {
namespace {

// GLFW's own words for its last error (glfwSetErrorCallback), for the messages that give up.
std::string& glfw_error() {
    static std::string last;
    return last;
}
std::string with_glfw_error(const std::string& what) { return glfw_error().empty() ? what : what + ": " + glfw_error(); }

Window& self(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

}  // namespace

Window::Window(int width, int height, const std::string& title, bool fullscreen) {
    glfwSetErrorCallback([](int, const char* description) { glfw_error() = description ? description : ""; });
    if (!glfwInit()) throw std::runtime_error(with_glfw_error("cannot initialise GLFW"));
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);  // Vulkan draws, not OpenGL
    GLFWmonitor* monitor = fullscreen ? glfwGetPrimaryMonitor() : nullptr;
    const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
    if (fullscreen && !mode) {
        glfwTerminate();
        throw std::runtime_error(with_glfw_error("--fullscreen: no monitor to fill"));
    }
    if (mode) width = mode->width, height = mode->height;
    handle = glfwCreateWindow(width, height, title.c_str(), monitor, nullptr);
    if (!handle) {
        glfwTerminate();
        throw std::runtime_error(with_glfw_error("cannot open a window"));
    }
    glfwSetWindowUserPointer(handle, this);
    glfwSetFramebufferSizeCallback(handle, [](GLFWwindow* w, int, int) { self(w).resized = true; });
    glfwSetKeyCallback(handle, [](GLFWwindow* w, int key, int, int action, int) {
        Window& s = self(w);
        if (action == GLFW_PRESS) {
            s.pressed.push_back(key);
            s.held.insert(key);
        } else if (action == GLFW_RELEASE) {
            s.held.erase(key);
        }
    });
    glfwSetScrollCallback(handle, [](GLFWwindow* w, double, double dy) { self(w).wheel += dy; });
    glfwSetMouseButtonCallback(handle, [](GLFWwindow* w, int, int action, int) {
        if (action == GLFW_PRESS) glfwGetCursorPos(w, &self(w).press_at.x, &self(w).press_at.y);
    });
    glfwSetCursorPosCallback(handle, [](GLFWwindow* w, double x, double y) {
        Window& s = self(w);
        const glm::dvec2 now(x, y);
        const bool left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        const bool middle = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
        if (left || middle) {
            s.drag += now - s.cursor;
            s.drag_button = middle ? GLFW_MOUSE_BUTTON_MIDDLE : GLFW_MOUSE_BUTTON_LEFT;
            s.drag_shift =
                glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(w, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
        }
        s.cursor = now;
    });
}

Window::~Window() {
    glfwDestroyWindow(handle);
    glfwTerminate();
}

VkExtent2D Window::framebuffer() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(handle, &w, &h);
    return {uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0))};
}

}  // namespace viewer
