// llvmpipe's loop limiter against the lighting pass's longest sequence of loops, through a probe
// shader (tests/shaders/loop_limit_probe.comp). lavapipe stops an invocation's loops after
// LLVMPIPE_LOOP_LIMIT iterations in total, without a word; shared.h's static_asserts keep every
// pass's loops below it by counting iterations as the source writes them. This checks that count
// where it could be wrong: a loop inside judge_node (one a visit) that the compiler kept would
// multiply a walk's iterations, and a walk of OWN_CUT_VISITS visits would then stop early.
//
// A control first: a plain loop asked for more than the limit must come back short, so that the
// probe can see the limiter at all (on a device without one, this test says so and fails).
#include <cstring>

#include <gtest/gtest.h>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu_test_support.h"
#include "loop_limit_probe_comp.h"
#include "render/compute_step.h"
#include "render/frame_params.h"
#include "render/light_tree.h"
#include "shared.h"

namespace {

using test_support::gpu;

class LoopLimit : public test_support::GpuTest {};

TEST_F(LoopLimit, APixelsLongestLoopsRunToTheirEnd) {
    const gpu::Context& ctx = *gpu().ctx;
    // As many lights as a walk of every node takes OWN_CUT_VISITS - 1 visits: a complete tree of
    // 2 x lights - 1 nodes, none empty. Above a floor at the origin, so that none is skipped.
    constexpr uint32_t lights = OWN_CUT_VISITS / 2;
    scene::Scene s = test_support::small_scene(4, 4);
    s.point_lights.clear();
    for (uint32_t i = 0; i < lights; ++i)
        s.point_lights.push_back(
            {{double(i % 128) - 63.5, 1.0 + double(i % 7) * 0.25, double(i / 128) - 63.5}, glm::dvec3(0.01), std::nullopt});
    const render::LightTree tree = render::upload_light_tree(ctx, s, glm::dvec3(0.0));
    ASSERT_EQ(tree.leaf_base, lights);

    using namespace gpu::binding;
    static constexpr gpu::Binding bindings[] = {{uniform, "FrameBlock"}, {texels, "nodes"}, {storage, "Results"}};
    const gpu::Pipeline pipeline = render::create_compute_step(ctx, "loop_limit_probe", shader_loop_limit_probe_comp,
                                                               bindings, sizeof(shared::TreeCut));
    const shared::FrameParams params = render::make_frame_params(s, lights, glm::dvec3(0.0));
    const gpu::Buffer frame =
        gpu::create_buffer(ctx, sizeof params, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, gpu::BufferMemory::uniform);
    std::memcpy(frame.mapped, &params, sizeof params);
    const gpu::Buffer out =
        gpu::create_buffer(ctx, 2 * sizeof(glm::uvec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::BufferMemory::readback);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    render::bind_compute_step(ctx, cmd, pipeline, {frame.buffer, tree.view.view, out.buffer});
    const shared::TreeCut push{tree.leaf_base, tree.lights, tree.lights, 0u};
    vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, 2, 1, 1);
    gpu::buffer_barrier(cmd, out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    runner.submit_and_wait();
    const auto* got = static_cast<const glm::uvec4*>(out.mapped);

    std::printf("control: %u of %u iterations; pixel: %u, %u lights in %u visits, %u\n", got[0].x,
                LLVMPIPE_LOOP_LIMIT + 1000u, got[1].x, got[1].y, got[1].z, got[1].w);
    EXPECT_LT(got[0].x, LLVMPIPE_LOOP_LIMIT + 1000u) << "the limiter did not stop the control loop: is this lavapipe?";
    EXPECT_GE(got[0].x + 1u, LLVMPIPE_LOOP_LIMIT) << "the limiter stopped the control loop before LLVMPIPE_LOOP_LIMIT";
    EXPECT_EQ(got[1].x, 2u * CUT_CAPACITY) << "the tile's cut and parallel lights";
    EXPECT_EQ(got[1].y, lights) << "the walk's lights: a walk cut short takes fewer";
    EXPECT_EQ(got[1].z, 2u * lights - 1u) << "the walk's visits";
    EXPECT_EQ(got[1].w, LIGHTS_PER_DISPATCH) << "every light of a first range, after the walks";
}

}  // namespace
