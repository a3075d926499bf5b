// The frame owns the barriers between passes (gpu/barriers.h): the passes declare what they use,
// and a consumer the passes know nothing about (a presentation target of the test's own, beside
// the headless ReadbackTarget) asks for the state it needs. Synchronization
// validation (on in every GPU test) checks the barriers; the images are checked bit for bit.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/barrier_log.h"
#include "gpu/barriers.h"
#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu_test_support.h"
#include "render/presentation_target.h"
#include "render/readback_target.h"
#include "render/renderer.h"
#include "render/specialisation.h"
#include "render/view.h"

namespace {

using test_support::gpu;

class FrameBarriers : public test_support::GpuTest {};

constexpr VkFormat rgba32f = VK_FORMAT_R32G32B32A32_SFLOAT;

// Catches: a tracker that records a barrier where none is needed (a read the last barrier already
// made visible), or none where one is (a second reader in another stage, a write after reads, a
// layout change), and a buffer's first write that waits for nothing.
TEST_F(FrameBarriers, OnlyTheBarriersTheNextUseNeeds) {
    const gpu::Context& ctx = *gpu().ctx;
    const gpu::Image image =
        gpu::create_image(ctx, {8, 8}, rgba32f, VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    const gpu::Buffer buffer = gpu::create_buffer(ctx, 64, VK_BUFFER_USAGE_TRANSFER_DST_BIT, gpu::BufferMemory::readback);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::compute_write, true}}), 1u);  // UNDEFINED -> GENERAL
    EXPECT_EQ(image.state.layout, VK_IMAGE_LAYOUT_GENERAL);
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::compute_read}}), 1u);  // read after write
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::compute_read}}), 0u);  // already visible
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::copy_read}}), 1u);     // another stage
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::compute_read}}), 0u);
    EXPECT_EQ(image.state.read_stages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT);
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::blit_read}}), 1u);  // a layout change
    EXPECT_EQ(image.state.layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    EXPECT_EQ(gpu::hand_over(cmd, {{&image, gpu::use::compute_write, true}}), 1u);  // waits for every read
    EXPECT_EQ(image.state.write_stages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
    EXPECT_EQ(image.state.read_stages, VK_PIPELINE_STAGE_2_NONE);
    EXPECT_EQ(gpu::hand_over(cmd, {}, {{&buffer, gpu::use::copy_write}}), 0u);  // nothing before it
    EXPECT_EQ(gpu::hand_over(cmd, {}, {{&buffer, gpu::use::host_read}}), 1u);
    runner.submit_and_wait();
}

// A presentation target no pass knows of: it blits the frame's colour image (a stage and a
// layout no pass names) into an image of its own, and copies that to the host.
class BlitTarget : public render::PresentationTarget {
public:
    BlitTarget(const gpu::Context& ctx, VkExtent2D extent)
        : extent_(extent),
          // (create_image makes a view, which needs a usage with views: storage.)
          blitted_(gpu::create_image(
              ctx, extent, rgba32f,
              VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_STORAGE_BIT)),
          host_(gpu::create_buffer(ctx, VkDeviceSize(extent.width) * extent.height * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                   gpu::BufferMemory::readback)) {}

    void record(VkCommandBuffer cmd, const render::FrameOutput& frame) override {
        const gpu::Image& color = *frame.targets.color();
        const gpu::Access blit_write{VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
        gpu::hand_over(cmd, {{&color, gpu::use::blit_read}, {&blitted_, blit_write, true}});
        VkImageBlit region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffsets[1] = region.dstOffsets[1] = {int32_t(extent_.width), int32_t(extent_.height), 1};
        vkCmdBlitImage(cmd, color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, blitted_.image,
                       VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region, VK_FILTER_NEAREST);
        const gpu::Access copy_source{VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT,
                                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
        gpu::hand_over(cmd, {{&blitted_, copy_source}}, {{&host_, gpu::use::copy_write}});
        VkBufferImageCopy copy{};
        copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        copy.imageExtent = {extent_.width, extent_.height, 1};
        vkCmdCopyImageToBuffer(cmd, blitted_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, host_.buffer, 1, &copy);
        gpu::hand_over(cmd, {}, {{&host_, gpu::use::host_read}});
    }
    const gpu::Buffer& host() const { return host_; }

private:
    VkExtent2D extent_;
    gpu::Image blitted_;
    gpu::Buffer host_;
};

// Catches: a pass whose entry barrier assumes who read its output last, and a presentation
// target that depends on which pass came before it. Three frames share the targets in one
// command buffer: to BlitTarget, to the headless ReadbackTarget, to BlitTarget again. The second
// frame's lighting pass must wait for the blit (a stage and layout no pass names), the third's
// for the readback's copy (same layout as the lighting pass's, another stage): sync validation
// reports a write-after-read hazard otherwise. Both targets' images, and the readback's
// G-buffer, equal Renderer::render's bit for bit.
TEST_F(FrameBarriers, TwoPresentationTargetsTakingTurns) {
    const gpu::Context& ctx = *gpu().ctx;
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(ctx.physical_device, rgba32f, &props);
    const VkFormatFeatureFlags blit = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT;
    if ((props.optimalTilingFeatures & blit) != blit) GTEST_SKIP() << ctx.device_name() << " cannot blit RGBA32F";

    const scene::PreparedScene prepared = scene::prepare(test_support::small_scene(40, 24));
    const scene::Scene& s = prepared.scene();
    const render::Frame expected = gpu().renderer->render(prepared, {render::Method::deferred});
    const VkExtent2D extent{uint32_t(s.width), uint32_t(s.height)};
    const render::GpuScene g =
        render::upload_scene(ctx, std::make_shared<const scene::PreparedScene>(prepared), s.camera.position);
    const render::ViewTargets targets =
        render::create_view_targets(ctx, render::Method::deferred, extent, render::GBufferPrecision::fp32, g.lights.count);
    render::FrameInputs inputs = render::create_frame_inputs(ctx, extent);
    render::write_frame_params(inputs, g.scene(), g.lights.count, g.origin);
    const render::Specialisation shading = render::shading_specialisation(g.scene(), true);
    gpu::TimestampQueries timestamps(ctx, 8);
    BlitTarget blitted(ctx, extent);
    render::ReadbackTarget readback(ctx, targets);

    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    gpu().renderer->record(cmd, g, targets, shading, inputs, timestamps, blitted);
    gpu().renderer->record(cmd, g, targets, shading, inputs, timestamps, readback);
    gpu().renderer->record(cmd, g, targets, shading, inputs, timestamps, blitted);
    runner.submit_and_wait();

    const size_t bytes = expected.color.size() * sizeof(float);
    ASSERT_EQ(blitted.host().size, bytes);
    EXPECT_EQ(std::memcmp(blitted.host().mapped, expected.color.data(), bytes), 0)
        << "the blitted frame differs from render's";
    EXPECT_EQ(readback.color(), expected.color) << "the second frame differs from render's";
    const auto same = [](const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
        return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)) == 0;
    };
    EXPECT_TRUE(same(readback.position(), expected.gbuffer.position));
    EXPECT_TRUE(same(readback.normal(), expected.gbuffer.normal));
    EXPECT_TRUE(same(readback.albedo(), expected.gbuffer.albedo));
    EXPECT_TRUE(same(readback.specular(), expected.gbuffer.specular));
}

// The barriers of one frame of `method` with `lights` point lights over the small scene (a few
// pixels: what is counted is what is recorded), as the frame records them.
std::vector<gpu::LoggedBarrier> frame_barriers(render::Method method, int lights) {
    scene::Scene s = test_support::small_scene(16, 8);
    s.point_lights.clear();
    for (int i = 0; i < lights; ++i)
        s.point_lights.push_back({{std::sin(i * 0.37) * 3.0, 1.0 + (i % 7) * 0.2, std::cos(i * 0.37) * 3.0},
                                  glm::dvec3(1.0 / lights),
                                  std::nullopt});
    s.tree_min_lights = 0;  // deferred-tree's own passes, not every light's
    const scene::PreparedScene prepared = scene::prepare(std::move(s));
    gpu::BarrierLog log;
    gpu().renderer->render(prepared, {method});
    return log.barriers();
}

// How many of `barriers` make one compute dispatch's shader writes visible to the next one's
// reads: images (`image`) or buffers.
size_t compute_to_compute(const std::vector<gpu::LoggedBarrier>& barriers, bool image) {
    size_t n = 0;
    for (const gpu::LoggedBarrier& b : barriers)
        n += b.image == image && b.src_stage == VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT &&
                     b.dst_stage == VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT &&
                     (b.src_access & VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT) != 0 &&
                     (b.dst_access & VK_ACCESS_2_SHADER_STORAGE_READ_BIT) != 0
                 ? 1
                 : 0;
    return n;
}

// Catches: a light range's dispatch that does not wait for the one before it, which reads and adds
// to the image that one writes. Neither synchronization validation (which misses that storage
// image's accesses through push descriptors) nor the image (lavapipe runs one dispatch after
// another) shows it; the recorded barriers do:
// one between each two of the lighting pass's dispatches, and no other image barrier between
// compute dispatches in a frame of the lighting methods.
TEST_F(FrameBarriers, EachLightRangeWaitsForTheOneBefore) {
    for (render::Method method :
         {render::Method::deferred_naive, render::Method::deferred, render::Method::deferred_tree}) {
        const std::string name = render::method_name(method);
        EXPECT_EQ(compute_to_compute(frame_barriers(method, LIGHTS_PER_DISPATCH), true), 0u) << name << ", one range";
        EXPECT_EQ(compute_to_compute(frame_barriers(method, LIGHTS_PER_DISPATCH + 1), true), 1u) << name << ", two ranges";
        EXPECT_EQ(compute_to_compute(frame_barriers(method, 2 * LIGHTS_PER_DISPATCH + 1), true), 2u)
            << name << ", three ranges";
    }
}

// Catches: the light cut's second step (light_cut.comp) not waiting for the first's tile surfaces,
// or the lighting pass not waiting for the cut's lists and pool (synchronization validation reports
// these buffers' hazards too). A frame of deferred-tree records those three buffer barriers
// between compute dispatches, deferred-naive none.
TEST_F(FrameBarriers, TheLightCutsStepsWaitForEachOther) {
    EXPECT_EQ(compute_to_compute(frame_barriers(render::Method::deferred_naive, 100), false), 0u);
    EXPECT_EQ(compute_to_compute(frame_barriers(render::Method::deferred_tree, 100), false), 3u)
        << "the tile surfaces before the cut; the lists and the pool before the lighting";
}

}  // namespace
