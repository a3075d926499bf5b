// The Vulkan context: instance, validation messenger, the chosen physical device, one queue.
// Headless by default: no window-system extension is needed, so it runs without DISPLAY; a
// window's surface is made here when asked for (the viewer), and the queue then presents to it.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace gpu {

struct ContextOptions {
    std::string device_name;  // case-insensitive substring of the device name; empty = best device
    bool validate = false;    // VK_LAYER_KHRONOS_validation with synchronization validation
    // For a window (both or neither): the instance extensions its surface needs, and a function
    // that makes the surface once the instance exists. The device chosen must then present to it
    // from its queue, and gets VK_KHR_swapchain.
    std::vector<std::string> instance_extensions;
    std::function<VkSurfaceKHR(VkInstance)> create_surface;
};

// Counted by the debug messenger; the tests fail on any error.
struct ValidationCounts {
    std::atomic<int> errors{0};
    std::atomic<int> warnings{0};
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkSurfaceKHR surface = VK_NULL_HANDLE;  // a window's, when ContextOptions asked for one
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory_properties{};
    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
    std::string driver_info;  // driver name and version string, for reports
    // shaderFloat64, enabled where the device has it: the light tree's refit on the GPU sums in
    // double as the host's build does (render/light_tree_refit_pass.h); without it the host rebuilds.
    bool float64 = false;
    std::unique_ptr<ValidationCounts> validation = std::make_unique<ValidationCounts>();

    Context() = default;
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    ~Context();

    std::string device_name() const { return properties.deviceName; }
};

// Throws VulkanError when no device meets the requirements (Vulkan 1.3, push descriptors,
// timestamps on a graphics+compute queue), naming what is missing.
std::unique_ptr<Context> create_context(const ContextOptions& options);

}  // namespace gpu
