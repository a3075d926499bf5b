// The headless presentation target: the frame's images copied into host buffers and decoded
// (render, bench and the tests read every frame this way).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "gpu/resources.h"
#include "render/presentation_target.h"
#include "shared.h"

namespace gpu {
struct Context;
}

namespace render {

class ReadbackTarget : public PresentationTarget {
public:
    // Readback buffers for what `targets` holds: the G-buffer's colour images (deferred methods),
    // the colour image (all but `reference`), and what the lighting statistics read of the tile
    // lists where the method fills them (deferred, deferred-tree), since those are device-local.
    ReadbackTarget(const gpu::Context& ctx, const ViewTargets& targets);

    // Copies the images and the lists, and hands the copies and the statistics over to the host.
    void record(VkCommandBuffer cmd, const FrameOutput& frame) override;

    // After the frame's fence: the images as floats, RGBA per pixel, top row first (empty where
    // `targets` had no such image).
    std::vector<glm::vec4> position() const, normal() const, albedo() const, specular() const;
    std::vector<float> color() const;
    // deferred-tree: the proven relative error bound per pixel, top row first; else empty.
    std::vector<float> error_bound() const;
    // After the frame's fence, where the method fills the lists: TileList per tile, the entries the
    // tiles took of the pool, and (the culling pass's) the light count per coarse tile; else empty
    // (and 0).
    std::vector<shared::TileList> tile_lists() const;
    uint32_t pool_used() const;
    std::vector<uint32_t> coarse_counts() const;

private:
    struct Copy {
        const gpu::Image* image;
        gpu::Buffer buffer;
    };
    struct BufferCopy {
        const gpu::Buffer* source;
        gpu::Buffer buffer;
    };
    // The G-buffer's images in binding order (if any), then the colour image (if any), then the
    // error bound (if any).
    std::vector<Copy> copies_;
    std::vector<BufferCopy> list_copies_;  // lists, pool use, then coarse counts (if any)
    bool gbuffer_ = false, color_ = false, error_bound_ = false;
};

}  // namespace render
