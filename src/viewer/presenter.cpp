#include "viewer/presenter.h"

#include "gpu/barriers.h"
#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/shader_library.h"
#include "render/lighting_pass.h"
#include "shared.h"

namespace viewer {
namespace {

struct PresentConstants {
    glm::uvec4 mode;
    glm::vec4 params;
};

// The bindings of shaders/present.comp and present_gbuffer.comp, in binding order (checked
// against their SPIR-V when the pipelines are made).
using namespace gpu::binding;
constexpr gpu::Binding present_bindings[] = {{image, "radiance"},       {image, "display"}, {storage, "Stats"},
                                             {storage, "LogLuminance"}, {image, "truth"},   {image, "error_bound"}};
constexpr gpu::Binding present_gbuffer_bindings[] = {
    {image, "g_position"}, {image, "g_normal"}, {image, "g_albedo"}, {image, "g_specular"}, {image, "display"}};

gpu::Pipeline compute_pipeline(const gpu::Context& ctx, const char* name, std::span<const uint32_t> spirv,
                               std::span<const gpu::Binding> bindings, std::span<const uint32_t> spec = {}) {
    const gpu::PipelineInterface iface =
        gpu::pass_interface(name, bindings, sizeof(PresentConstants), VK_SHADER_STAGE_COMPUTE_BIT);
    return gpu::create_compute_pipeline(ctx, spirv, iface, spec);
}

}  // namespace

Presenter::Presenter(const gpu::Context& ctx) : ctx_(ctx), no_error_bound_(render::create_error_bound_image(ctx, {1, 1})) {
    const uint32_t lit = 0, statistics = 1;
    lit_ = compute_pipeline(ctx, "present", gpu::shaders::present_comp(), present_bindings, {&lit, 1});
    statistics_ = compute_pipeline(ctx, "present", gpu::shaders::present_comp(), present_bindings, {&statistics, 1});
    gbuffer_.emplace(
        render::GBufferPrecision::fp32,
        compute_pipeline(ctx, "present_gbuffer", gpu::shaders::present_gbuffer_comp(), present_gbuffer_bindings));
    gbuffer_.emplace(
        render::GBufferPrecision::fp16,
        compute_pipeline(ctx, "present_gbuffer", gpu::shaders::present_gbuffer_fp16_comp(), present_gbuffer_bindings));
}

Presenter::Picture Presenter::create_picture(VkExtent2D extent) const {
    return {gpu::create_image(ctx_, extent, VK_FORMAT_R8G8B8A8_UNORM,
                              VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT)};
}

gpu::Buffer Presenter::create_log_luminance(VkExtent2D extent) const {
    // A sixteenth of the pixels, read by the host after every frame: read back where it is written.
    return gpu::create_buffer(ctx_, VkDeviceSize(samples(extent.width)) * samples(extent.height) * sizeof(float),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::BufferMemory::readback);
}

bool Presenter::shows(int view, render::Method method) {
    const render::MethodPasses m = render::method_passes(method);
    if (view == VIEW_LIT) return true;
    if (method == render::Method::reference) return false;  // the viewer holds only its image (Viewer::record_reference)
    if (view == VIEW_EVALUATIONS || view == VIEW_EFFICIENCY) return m.lighting;
    if (view == VIEW_DIFFERENCE) return method != render::Method::deferred_naive && method != render::Method::reference;
    if (view == VIEW_ERROR_BOUND) return m.light_cut;
    return m.gbuffer;
}

void Presenter::record(VkCommandBuffer cmd, const render::ViewTargets& t, const render::ViewTargets* truth,
                       const gpu::Buffer& stats, const PresentSettings& settings, const Picture& picture,
                       const gpu::Buffer& log_luminance, VkImage swapchain_image, VkExtent2D swapchain_extent) {
    const VkExtent2D tiles = render::tile_grid(t.extent);
    const PresentConstants constants{{uint32_t(settings.view), tiles.width, t.error_bound ? 1u : 0u, 0},
                                     {float(settings.exposure), float(settings.heat_top), float(settings.position_scale),
                                      float(settings.max_shininess)}};
    const bool gbuffer_view = settings.view >= VIEW_POSITION && settings.view <= VIEW_SHININESS;
    // The forward methods have none: a 1x1 image stands in, never read.
    const gpu::Image* error_bound = t.error_bound ? &*t.error_bound : &no_error_bound_;
    const gpu::Pipeline& p = gbuffer_view ? gbuffer_.at(t.precision) : settings.view == VIEW_LIT ? lit_ : statistics_;
    // In the order of the binding tables above.
    const gpu::DescriptorWrites writes =
        gbuffer_view
            ? gpu::descriptors_in_order(p, {t.gbuffer->position.view, t.gbuffer->normal.view, t.gbuffer->albedo.view,
                                            t.gbuffer->specular.view, picture.image.view})
            : gpu::descriptors_in_order(p, {t.color()->view, picture.image.view, stats.buffer, log_luminance.buffer,
                                            truth ? truth->color()->view : t.color()->view, error_bound->view});
    // What the dispatch reads, from whichever pass wrote it; the picture, overwritten.
    std::vector<gpu::ImageUse> images{{&picture.image, gpu::use::compute_write, true}};
    if (gbuffer_view)
        for (const gpu::Image* image : t.gbuffer->color_images()) images.push_back({image, gpu::use::compute_read});
    else
        for (const gpu::Image* image : {t.color(), truth ? truth->color() : nullptr, error_bound})
            if (image) images.push_back({image, gpu::use::compute_read});
    gpu::hand_over(cmd, images, {{&stats, gpu::use::compute_read}, {&log_luminance, gpu::use::compute_write}});
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    gpu::push_descriptors(ctx_, cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p, writes);
    vkCmdPushConstants(cmd, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(constants), &constants);
    vkCmdDispatch(cmd, (t.extent.width + 7) / 8, (t.extent.height + 7) / 8, 1);
    // The host reads the statistics and the luminance samples once the frame's fence signals.
    gpu::hand_over(cmd, {{&picture.image, gpu::use::blit_read}},
                   {{&stats, gpu::use::host_read}, {&log_luminance, gpu::use::host_read}});

    gpu::transition_images(cmd, {// The acquire semaphore is waited on at the blit stage: the transition follows it.
                                 {swapchain_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_PIPELINE_STAGE_2_BLIT_BIT,
                                  VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_NONE, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                  VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL}});
    VkImageBlit blit{};
    blit.srcSubresource = blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {int32_t(t.extent.width), int32_t(t.extent.height), 1};
    blit.dstOffsets[1] = {int32_t(swapchain_extent.width), int32_t(swapchain_extent.height), 1};
    // Nearest: at the same size the bytes arrive as they are (equal to color.png's); scaled up
    // while moving, the reduced resolution shows as what it is.
    vkCmdBlitImage(cmd, picture.image.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, swapchain_image,
                   VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &blit, VK_FILTER_NEAREST);
}

}  // namespace viewer
