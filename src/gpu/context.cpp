#include "gpu/context.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <vector>

#include "gpu/vk_check.h"

namespace gpu {
namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* counts = static_cast<ValidationCounts*>(user);
    const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    (is_error ? counts->errors : counts->warnings)++;
    std::fprintf(stderr, "vulkan %s: %s\n", is_error ? "error" : "warning", data->pMessage);
    return VK_FALSE;
}

bool has_layer(const char* name) {
    uint32_t count = 0;
    VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
    std::vector<VkLayerProperties> layers(count);
    VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool has_device_extension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr));
    std::vector<VkExtensionProperties> extensions(count);
    VK_CHECK(vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data()));
    return std::any_of(extensions.begin(), extensions.end(),
                       [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

// Higher is better: a real GPU before an integrated one before lavapipe.
int type_rank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
        default: return 0;
    }
}

// Returns why `device` cannot run shadelab (and present to `surface`, when there is one), or an
// empty string; sets `family` on success.
std::string unsuitable_reason(VkPhysicalDevice device, VkSurfaceKHR surface, uint32_t& family) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(device, &props);
    if (props.apiVersion < VK_API_VERSION_1_3) return "needs Vulkan 1.3 (dynamic rendering, synchronization2)";
    if (!has_device_extension(device, VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME)) return "needs VK_KHR_push_descriptor";
    if (!props.limits.timestampComputeAndGraphics) return "needs timestamps on graphics and compute queues";
    if (surface && !has_device_extension(device, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) return "needs VK_KHR_swapchain";
    // The culling and lighting passes reduce in subgroups (add, min, max, exclusive add).
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
    vkGetPhysicalDeviceProperties2(device, &props2);
    const VkSubgroupFeatureFlags ops = VK_SUBGROUP_FEATURE_BASIC_BIT | VK_SUBGROUP_FEATURE_ARITHMETIC_BIT;
    if ((subgroup.supportedOperations & ops) != ops || !(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT))
        return "needs subgroup arithmetic in compute shaders";

    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    const VkQueueFlags needed = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (uint32_t i = 0; i < count; ++i) {
        VkBool32 presents = VK_TRUE;
        if (surface) VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(device, i, surface, &presents));
        if ((families[i].queueFlags & needed) == needed && families[i].timestampValidBits > 0 && presents) {
            family = i;
            return {};
        }
    }
    return surface ? "no graphics+compute queue with timestamps that presents to the window"
                   : "no graphics+compute queue with timestamps";
}

}  // namespace

Context::~Context() {
    if (device) vkDestroyDevice(device, nullptr);
    if (surface) vkDestroySurfaceKHR(instance, surface, nullptr);
    if (messenger) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance, messenger, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
}

std::unique_ptr<Context> create_context(const ContextOptions& options) {
    auto ctx = std::make_unique<Context>();
    const char* validation_layer = "VK_LAYER_KHRONOS_validation";

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "shadelab";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> layers, extensions;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    // Validation messages only. Left out: performance hints (the one the layer gives here, a copy
    // from GENERAL layout, is by design: storage images live in GENERAL) and the loader's general
    // messages (a failure there also comes back as a VkResult, which names the call).
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    messenger_info.pfnUserCallback = on_validation_message;
    messenger_info.pUserData = ctx->validation.get();

    // Synchronization validation is off by default in the layer; the tests depend on it.
    VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;

    VkInstanceCreateInfo instance_info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    instance_info.pApplicationInfo = &app;
    if (options.validate) {
        if (!has_layer(validation_layer))
            throw VulkanError("--validate: VK_LAYER_KHRONOS_validation is not installed (Debian: vulkan-validationlayers)");
        layers.push_back(validation_layer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        // Chained so that instance creation itself is validated too.
        features.pNext = &messenger_info;
        instance_info.pNext = &features;
    }
    for (const std::string& e : options.instance_extensions) extensions.push_back(e.c_str());
    instance_info.enabledLayerCount = uint32_t(layers.size());
    instance_info.ppEnabledLayerNames = layers.data();
    instance_info.enabledExtensionCount = uint32_t(extensions.size());
    instance_info.ppEnabledExtensionNames = extensions.data();
    VkResult created = vkCreateInstance(&instance_info, nullptr, &ctx->instance);
    if (created == VK_ERROR_INCOMPATIBLE_DRIVER || created == VK_ERROR_INITIALIZATION_FAILED)
        throw VulkanError("no Vulkan driver found (vkCreateInstance: " + std::string(result_name(created)) +
                          "); install mesa-vulkan-drivers for lavapipe");
    VK_CHECK(created);

    if (options.validate) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx->instance, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(ctx->instance, &messenger_info, nullptr, &ctx->messenger));
    }

    if (options.create_surface) ctx->surface = options.create_surface(ctx->instance);

    uint32_t count = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(ctx->instance, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    VK_CHECK(vkEnumeratePhysicalDevices(ctx->instance, &count, devices.data()));
    if (devices.empty()) throw VulkanError("no Vulkan device found; install mesa-vulkan-drivers for lavapipe");

    std::string rejected;
    int best_rank = -1;
    for (VkPhysicalDevice candidate : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(candidate, &props);
        if (!options.device_name.empty() && lower(props.deviceName).find(lower(options.device_name)) == std::string::npos) {
            rejected += std::string(rejected.empty() ? "" : ", ") + props.deviceName;
            continue;
        }
        uint32_t family = 0;
        std::string reason = unsuitable_reason(candidate, ctx->surface, family);
        if (!reason.empty()) {
            rejected += std::string(rejected.empty() ? "" : ", ") + props.deviceName + " (" + reason + ")";
            continue;
        }
        if (type_rank(props.deviceType) > best_rank) {
            best_rank = type_rank(props.deviceType);
            ctx->physical_device = candidate;
            ctx->queue_family = family;
            ctx->properties = props;
        }
    }
    if (!ctx->physical_device) {
        std::string wanted =
            options.device_name.empty() ? "a suitable Vulkan device" : "device '" + options.device_name + "'";
        throw VulkanError("no " + wanted + "; found: " + (rejected.empty() ? "none" : rejected));
    }
    vkGetPhysicalDeviceMemoryProperties(ctx->physical_device, &ctx->memory_properties);

    VkPhysicalDeviceVulkan12Properties props12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &props12};
    vkGetPhysicalDeviceProperties2(ctx->physical_device, &props2);
    ctx->driver_info = std::string(props12.driverName) + " " + props12.driverInfo;

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = ctx->queue_family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features features13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    features13.dynamicRendering = VK_TRUE;
    features13.synchronization2 = VK_TRUE;
    features13.maintenance4 = VK_TRUE;  // required by 1.3; glslang's SPIR-V 1.6 uses LocalSizeId
    VkPhysicalDeviceFeatures2 features2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &features13};
    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(ctx->physical_device, &supported);
    ctx->float64 = supported.shaderFloat64 == VK_TRUE;
    features2.features.shaderFloat64 = supported.shaderFloat64;

    std::vector<const char*> device_extensions = {VK_KHR_PUSH_DESCRIPTOR_EXTENSION_NAME};
    if (ctx->surface) device_extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features2};
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = uint32_t(device_extensions.size());
    device_info.ppEnabledExtensionNames = device_extensions.data();
    VK_CHECK(vkCreateDevice(ctx->physical_device, &device_info, nullptr, &ctx->device));
    vkGetDeviceQueue(ctx->device, ctx->queue_family, 0, &ctx->queue);
    ctx->cmd_push_descriptor_set =
        reinterpret_cast<PFN_vkCmdPushDescriptorSetKHR>(vkGetDeviceProcAddr(ctx->device, "vkCmdPushDescriptorSetKHR"));
    return ctx;
}

}  // namespace gpu
