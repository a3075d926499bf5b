// One owner for every Vulkan object of a device: `destroy` (vkDestroy* or vkFreeMemory, which share
// the signature (device, handle, allocator)) runs when it dies or is replaced. Moves, never copies.
#pragma once

#include <utility>

#include <vulkan/vulkan.h>

namespace gpu {

template <typename T, void (*destroy)(VkDevice, T, const VkAllocationCallbacks*)>
class Handle {
public:
    Handle() = default;
    Handle(VkDevice device, T handle) : device_(device), handle_(handle) {}
    Handle(Handle&& o) noexcept : device_(o.device_), handle_(std::exchange(o.handle_, VK_NULL_HANDLE)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            device_ = o.device_;
            handle_ = std::exchange(o.handle_, VK_NULL_HANDLE);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }

    operator T() const { return handle_; }
    const T* ptr() const { return &handle_; }  // for calls that take an array of handles
    // Destroys what it holds and returns where a vkCreate* call on `device` writes the new handle.
    T* replace(VkDevice device) {
        reset();
        device_ = device;
        return &handle_;
    }
    void reset() {
        if (handle_) destroy(device_, handle_, nullptr);
        handle_ = VK_NULL_HANDLE;
    }

private:
    VkDevice device_ = VK_NULL_HANDLE;
    T handle_ = VK_NULL_HANDLE;
};

}  // namespace gpu
