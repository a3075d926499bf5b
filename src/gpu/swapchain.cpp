#include "gpu/swapchain.h"

#include <algorithm>

#include "gpu/context.h"
#include "gpu/vk_check.h"

namespace gpu {

Swapchain::Swapchain(const Context& ctx, VkExtent2D framebuffer, bool vsync) : ctx_(ctx), vsync_(vsync) {
    if (!ctx.surface) throw VulkanError("swapchain: the context has no window surface");
    uint32_t count = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device, ctx.surface, &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx.physical_device, ctx.surface, &count, formats.data()));
    for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
        for (const VkSurfaceFormatKHR& f : formats)
            if (format_ == VK_FORMAT_UNDEFINED && f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                format_ = f.format;
                color_space_ = f.colorSpace;
            }
    if (format_ == VK_FORMAT_UNDEFINED)
        throw VulkanError("the window offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM format (an X server at depth 24 does)");

    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical_device, ctx.surface, &count, nullptr));
    std::vector<VkPresentModeKHR> modes(count);
    VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx.physical_device, ctx.surface, &count, modes.data()));
    if (!vsync_)
        for (VkPresentModeKHR wanted : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
            if (present_mode_ == VK_PRESENT_MODE_FIFO_KHR && std::find(modes.begin(), modes.end(), wanted) != modes.end())
                present_mode_ = wanted;
    create(framebuffer, VK_NULL_HANDLE);
}

Swapchain::~Swapchain() {
    destroy_views();
    if (swapchain_) vkDestroySwapchainKHR(ctx_.device, swapchain_, nullptr);
}

void Swapchain::destroy_views() {
    for (VkImageView v : views_) vkDestroyImageView(ctx_.device, v, nullptr);
    views_.clear();
}

void Swapchain::create(VkExtent2D framebuffer, VkSwapchainKHR old) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical_device, ctx_.surface, &caps));
    // The surface's size where it dictates one, else the window's, within what it allows.
    extent_ = caps.currentExtent.width != UINT32_MAX
                  ? caps.currentExtent
                  : VkExtent2D{std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width),
                               std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height)};
    min_images_ = caps.minImageCount + 1;  // one more than the minimum: acquire need not wait on the display
    if (caps.maxImageCount > 0) min_images_ = std::min(min_images_, caps.maxImageCount);

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = ctx_.surface;
    info.minImageCount = min_images_;
    info.imageFormat = format_;
    info.imageColorSpace = color_space_;
    info.imageExtent = extent_;
    info.imageArrayLayers = 1;
    // A blit writes the picture, the overlay draws over it, and tests read it back.
    usage_ = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
             (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    info.imageUsage = usage_;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                              ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                              : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
    info.presentMode = present_mode_;
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    VK_CHECK(vkCreateSwapchainKHR(ctx_.device, &info, nullptr, &swapchain_));
    if (old) vkDestroySwapchainKHR(ctx_.device, old, nullptr);

    uint32_t count = 0;
    VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device, swapchain_, &count, nullptr));
    images_.resize(count);
    VK_CHECK(vkGetSwapchainImagesKHR(ctx_.device, swapchain_, &count, images_.data()));
    for (VkImage image : images_) {
        VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view.image = image;
        view.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view.format = format_;
        view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VK_CHECK(vkCreateImageView(ctx_.device, &view, nullptr, &views_.emplace_back()));
    }
}

void Swapchain::recreate(VkExtent2D framebuffer) {
    VK_CHECK(vkDeviceWaitIdle(ctx_.device));
    destroy_views();
    VkSwapchainKHR old = swapchain_;
    swapchain_ = VK_NULL_HANDLE;
    create(framebuffer, old);
}

bool Swapchain::acquire(VkSemaphore acquired, uint32_t& index) {
    const VkResult r = vkAcquireNextImageKHR(ctx_.device, swapchain_, UINT64_MAX, acquired, VK_NULL_HANDLE, &index);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) return false;
    if (r != VK_SUBOPTIMAL_KHR) VK_CHECK(r);
    return true;  // suboptimal: this image can still be presented; present() asks for the rebuild
}

bool Swapchain::present(uint32_t index, VkSemaphore rendered) {
    VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &rendered;
    info.swapchainCount = 1;
    info.pSwapchains = &swapchain_;
    info.pImageIndices = &index;
    const VkResult r = vkQueuePresentKHR(ctx_.queue, &info);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return false;
    VK_CHECK(r);
    return true;
}

}  // namespace gpu
