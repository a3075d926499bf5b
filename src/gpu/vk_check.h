// Every VkResult is checked; a failure names the call, the file and the line.
#pragma once

#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace gpu {

struct VulkanError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* result_name(VkResult result);

[[noreturn]] void throw_vulkan_error(VkResult result, const char* call, const char* file, int line);

}  // namespace gpu

#define VK_CHECK(call)                                                                                              \
    do {                                                                                                            \
        VkResult vk_check_result_ = (call);                                                                         \
        if (vk_check_result_ != VK_SUCCESS) ::gpu::throw_vulkan_error(vk_check_result_, #call, __FILE__, __LINE__); \
    } while (0)
