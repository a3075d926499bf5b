// The headless presentation target: the frame's images copied into host buffers and decoded
// (render, bench and the tests read every frame this way).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "render/presentation_target.h"

namespace gpu {
struct Context;
}

namespace render {

class ReadbackTarget : public PresentationTarget {
public:
    // Host buffers for what `targets` holds: the G-buffer's colour images (deferred methods) and
    // the colour image (all but `reference`).
    ReadbackTarget(const gpu::Context& ctx, const ViewTargets& targets);

    // Copies the images and hands them, the statistics and the tile lists over to the host.
    void record(VkCommandBuffer cmd, const FrameOutput& frame) override;

    // After the frame's fence: the images as floats, RGBA per pixel, top row first (empty where
    // `targets` had no such image).
    std::vector<glm::vec4> position() const, normal() const, albedo() const, specular() const;
    std::vector<float> color() const;

private:
    struct Copy {
        const gpu::Image* image;
        gpu::Buffer buffer;
    };
    std::vector<Copy> copies_;  // the G-buffer's images in binding order (if any), then the colour image (if any)
    bool gbuffer_ = false, color_ = false;
};

}  // namespace render
