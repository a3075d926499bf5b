// The window's images: a swapchain over the context's surface, remade when the window's size
// changes or the surface says it is out of date or suboptimal. The viewer writes sRGB-encoded
// bytes (the same encoding as color.png), so a UNORM format is chosen: an _SRGB one would encode
// them a second time, and lavapipe's _SRGB formats cannot be storage images anyway.
#pragma once

#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

namespace gpu {

struct Context;

class Swapchain {
public:
    // `framebuffer`: the window's size in pixels, not 0x0 (the caller waits while minimised).
    // `vsync` = false asks for MAILBOX, else IMMEDIATE, where the surface offers them (FIFO otherwise).
    Swapchain(const Context& ctx, VkExtent2D framebuffer, bool vsync);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Waits for the device to be idle, then replaces the images.
    void recreate(VkExtent2D framebuffer);
    // The next image's index, signalling `acquired`; false when the swapchain must be recreated.
    bool acquire(VkSemaphore acquired, uint32_t& index);
    // Presents `index` after `rendered`; false when the swapchain must be recreated.
    bool present(uint32_t index, VkSemaphore rendered);

    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    VkPresentModeKHR present_mode() const { return present_mode_; }
    const std::vector<VkImage>& images() const { return images_; }
    const std::vector<VkImageView>& views() const { return views_; }
    uint32_t min_image_count() const { return min_images_; }
    bool readable() const { return usage_ & VK_IMAGE_USAGE_TRANSFER_SRC_BIT; }  // can be copied from (screenshots)

private:
    void create(VkExtent2D framebuffer, VkSwapchainKHR old);
    void destroy_views();
    const Context& ctx_;
    bool vsync_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent_{};
    VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
    uint32_t min_images_ = 2;
    VkImageUsageFlags usage_ = 0;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
};

}  // namespace gpu
