// The Vulkan context: instance, validation messenger, the chosen physical device, one queue.
// Headless: no window-system extension is needed, so it runs without DISPLAY.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include <vulkan/vulkan.h>

namespace gpu {

struct ContextOptions {
    std::string device_name;  // case-insensitive substring of the device name; empty = best device
    bool validate = false;    // VK_LAYER_KHRONOS_validation with synchronization validation
};

// Counted by the debug messenger; the tests fail on any error.
struct ValidationCounts {
    std::atomic<int> errors{0};
    std::atomic<int> warnings{0};
};

struct Context {
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    uint32_t queue_family = 0;
    VkPhysicalDeviceProperties properties{};
    VkPhysicalDeviceMemoryProperties memory_properties{};
    PFN_vkCmdPushDescriptorSetKHR cmd_push_descriptor_set = nullptr;
    std::string driver_info;  // driver name and version string, for reports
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
