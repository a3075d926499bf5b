#include "bench/roofline.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "gpu/shader_library.h"
#include "render/frame_params.h"
#include "render/specialisation.h"
#include "shared.h"

namespace bench {
namespace {

constexpr int fma_chains = 8, fma_steps = 32;  // as in shaders/roofline_fma.comp

// The bindings of shaders/roofline_phong.comp and roofline_fma.comp, in binding order (checked
// against their SPIR-V when the pipeline is made).
constexpr gpu::Binding roofline_bindings[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, "FrameBlock"},
                                              {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "Sink"}};

// Median milliseconds of `frames` dispatches (after one warm-up) of `spirv` (the shader `name`)
// over width x height.
double time_dispatch(const gpu::Context& ctx, const char* name, std::span<const uint32_t> spirv,
                     const render::Specialisation& spec, const shared::FrameParams& params, int width, int height,
                     int frames) {
    const gpu::Pipeline pipeline =
        gpu::create_compute_pipeline(ctx, spirv, gpu::pass_interface(name, roofline_bindings), spec);
    gpu::Buffer frame =
        gpu::create_buffer(ctx, sizeof(params), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, gpu::BufferMemory::uniform);
    std::memcpy(frame.mapped, &params, sizeof(params));
    // Written by every pixel, never read: device-local, or the ceiling would include the bus.
    const gpu::Buffer sink = gpu::create_buffer(ctx, VkDeviceSize(width) * height * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                gpu::BufferMemory::gpu_only);

    const gpu::DescriptorWrites writes = gpu::descriptors_in_order(pipeline, {frame.buffer, sink.buffer});
    gpu::CommandRunner runner(ctx);
    gpu::TimestampQueries timestamps(ctx, 2);
    std::vector<double> ms;
    for (int f = 0; f < frames + 1; ++f) {
        VkCommandBuffer cmd = runner.begin();
        timestamps.reset(cmd);
        // Each dispatch overwrites the sink the previous one wrote.
        gpu::buffer_barrier(cmd, sink.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
        timestamps.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 0);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.pipeline);
        gpu::push_descriptors(ctx, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline, writes);
        vkCmdDispatch(cmd, (width + TILE_SIZE - 1) / TILE_SIZE, (height + TILE_SIZE - 1) / TILE_SIZE, 1);
        timestamps.write(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 1);
        runner.submit_and_wait();
        if (f > 0) ms.push_back(timestamps.read_ms(2)[1]);  // the first compiles the pipeline
    }
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
}

}  // namespace

Roofline measure_roofline(const gpu::Context& ctx, const scene::Scene& input, int width, int height, int lights,
                          int frames) {
    // The ceilings are rates per evaluation: one dispatch's worth of lights measures them, and
    // more would pass llvmpipe's loop limit (the loops would stop early, the rates would lie).
    lights = std::min(lights, int(LIGHTS_PER_DISPATCH));
    scene::Scene s = input;
    s.width = width;
    s.height = height;
    s.point_lights.clear();
    s.directional_lights.clear();
    s.light_generators.clear();
    s.area_lights.clear();
    s.fog.enabled = false;
    shared::FrameParams params = render::make_frame_params(s, uint32_t(lights), glm::dvec3(0.0));
    params.camera_position = glm::vec4(0.0f, 5.0f, 5.0f, 1.0f);
    const render::Specialisation spec = render::shading_specialisation(s, true);

    Roofline r{width, height, lights, frames};
    r.phong_ms =
        time_dispatch(ctx, "roofline_phong", gpu::shaders::roofline_phong_comp(), spec, params, width, height, frames);
    r.phong_evaluations_per_s = double(width) * height * lights / (r.phong_ms * 1e-3);
    // The FMA loop runs `lights` rounds of fma_steps x fma_chains per pixel.
    params.weights = glm::vec4(0.999f, 1e-4f, 0.0f, 0.0f);
    r.fma_ms = time_dispatch(ctx, "roofline_fma", gpu::shaders::roofline_fma_comp(), spec, params, width, height, frames);
    r.fma_per_s = double(width) * height * lights * fma_steps * fma_chains / (r.fma_ms * 1e-3);
    return r;
}

}  // namespace bench
