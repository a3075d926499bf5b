#include "gpu/vk_check.h"

#include <filesystem>

namespace gpu {

const char* result_name(VkResult result) {
    switch (result) {
#define SHADELAB_RESULT(name) \
    case name: return #name;
        SHADELAB_RESULT(VK_SUCCESS)
        SHADELAB_RESULT(VK_NOT_READY)
        SHADELAB_RESULT(VK_TIMEOUT)
        SHADELAB_RESULT(VK_INCOMPLETE)
        SHADELAB_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        SHADELAB_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        SHADELAB_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        SHADELAB_RESULT(VK_ERROR_DEVICE_LOST)
        SHADELAB_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        SHADELAB_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        SHADELAB_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        SHADELAB_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        SHADELAB_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        SHADELAB_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        SHADELAB_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        SHADELAB_RESULT(VK_ERROR_SURFACE_LOST_KHR)
        SHADELAB_RESULT(VK_ERROR_OUT_OF_DATE_KHR)
        SHADELAB_RESULT(VK_SUBOPTIMAL_KHR)
#undef SHADELAB_RESULT
        default: return "VkResult(unknown)";
    }
}

void throw_vulkan_error(VkResult result, const char* call, const char* file, int line) {
    throw VulkanError(std::string(call) + " failed with " + result_name(result) + " (" +
                      std::filesystem::path(file).filename().string() + ":" + std::to_string(line) + ")");
}

}  // namespace gpu
