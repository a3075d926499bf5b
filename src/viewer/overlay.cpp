#include "viewer/overlay.h"

#include <algorithm>
#include <cstdio>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>
#include <imgui.h>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu/swapchain.h"
#include "gpu/vk_check.h"
#include "render/method.h"
#include "shared.h"

namespace viewer {
namespace {

void check_imgui_result(VkResult r) {
    if (r != VK_SUCCESS) ::gpu::throw_vulkan_error(r, "ImGui Vulkan backend", __FILE__, __LINE__);
}

// The bar in the heat map's own colours (shared.h), its labels under it, kept within the bar's
// width so that none is cut off by the panel's edge.
void draw_legend(const HeatLegend& legend, float width) {
    ImGui::TextUnformatted(legend.what.c_str());
    const auto rgb = [](double r, double g, double b) { return ImVec4(float(r), float(g), float(b), 1.0f); };
    const ImVec4 stops[] = {rgb(HEAT_STOP_0), rgb(HEAT_STOP_1), rgb(HEAT_STOP_2), rgb(HEAT_STOP_3), rgb(HEAT_STOP_4)};
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float height = ImGui::GetTextLineHeight();
    for (int i = 0; i < 4; ++i) {
        const ImU32 left = ImGui::ColorConvertFloat4ToU32(stops[i]), right = ImGui::ColorConvertFloat4ToU32(stops[i + 1]);
        draw->AddRectFilledMultiColor(ImVec2(at.x + width * float(i) / 4, at.y),
                                      ImVec2(at.x + width * float(i + 1) / 4, at.y + height), left, right, right, left);
    }
    for (const auto& [t, label] : legend.ticks) {
        const float w = ImGui::CalcTextSize(label.c_str()).x;
        const float x = std::clamp(at.x + t * width - 0.5f * w, at.x, at.x + width - w);
        draw->AddLine(ImVec2(at.x + t * width, at.y + height), ImVec2(at.x + t * width, at.y + height + 3),
                      ImGui::GetColorU32(ImGuiCol_Text));
        draw->AddText(ImVec2(x, at.y + height + 3), ImGui::GetColorU32(ImGuiCol_Text), label.c_str());
    }
    ImGui::Dummy(ImVec2(width, 2 * height + 3));
    if (!legend.note.empty()) ImGui::TextWrapped("%s", legend.note.c_str());
}

// The settings a developer changes most, beside their keys; a number takes effect on Enter.
void draw_controls(const OverlayControls& c, std::vector<PanelEdit>& edits, float width) {
    if (!ImGui::CollapsingHeader("settings")) return;  // closed at first: the panel stays small
    ImGui::PushItemWidth(width);
    const std::string method = render::method_name(render::Method(c.method));
    char last_key = '1';
    for (const render::MethodInfo& m : render::methods()) last_key = std::max(last_key, m.viewer_key);
    if (ImGui::BeginCombo((std::string("method (1-") + last_key + ")").c_str(), method.c_str())) {
        for (const render::MethodInfo& m : render::methods())
            if (ImGui::Selectable(std::string(m.name).c_str(), int(m.method) == c.method))
                edits.push_back({"method", std::string(m.name)});
        ImGui::EndCombo();
    }
    const auto shown = std::find_if(c.views.begin(), c.views.end(), [&](const auto& v) { return v.first == c.view; });
    if (ImGui::BeginCombo("view (V)", shown == c.views.end() ? "" : shown->second.c_str())) {
        for (const auto& [view, name] : c.views)
            if (ImGui::Selectable(name.c_str(), view == c.view)) edits.push_back({"view", name});
        ImGui::EndCombo();
    }
    // A number field: its text, as typed, goes to the viewer's check (setting_edit.h) on Enter.
    const auto number = [&](const char* label, const char* setting, double value) {
        if (ImGui::InputDouble(label, &value, 0.0, 0.0, "%.6g", ImGuiInputTextFlags_EnterReturnsTrue)) {
            char text[64];
            std::snprintf(text, sizeof text, "%.17g", value);
            edits.push_back({setting, text});
        }
    };
    if (c.has_error) number("E", "error", c.error);
    number("cutoff (C/X)", "cutoff", c.cutoff);
    int lights = c.lights;
    if (ImGui::InputInt("lights (L/K)", &lights, 0, 0, ImGuiInputTextFlags_EnterReturnsTrue))
        edits.push_back({"lights", std::to_string(lights)});
    if (c.lights_time) ImGui::Text("lights at t = %.2f s%s (SPACE)", *c.lights_time, c.lights_playing ? "" : ", paused");
    bool automatic = c.auto_exposure;
    if (ImGui::Checkbox("auto exposure (E)", &automatic)) {
        char text[64];
        std::snprintf(text, sizeof text, "%.17g", c.exposure);
        edits.push_back({"exposure", automatic ? "auto" : text});
    }
    number("exposure (+/-)", "exposure", c.exposure);
    ImGui::PopItemWidth();
}

}  // namespace

Overlay::Overlay(const gpu::Context& ctx, GLFWwindow* window, const gpu::Swapchain& swapchain) : ctx_(ctx) {
    // ImGui's backend allocates its font's descriptor set from a pool of ours (the passes push theirs).
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pool_info.maxSets = 4;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    VK_CHECK(vkCreateDescriptorPool(ctx.device, &pool_info, nullptr, &pool_));

    // ImGui 1.86 draws in a render pass: one over the blitted picture (load), ending ready to present.
    VkAttachmentDescription attachment{};
    attachment.format = swapchain.format();
    attachment.samples = VK_SAMPLE_COUNT_1_BIT;
    attachment.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachment.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachment.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachment.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    attachment.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference color{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &color;
    // After the blit (and any readback copy) of the picture into the image.
    VkSubpassDependency after_blit{};
    after_blit.srcSubpass = VK_SUBPASS_EXTERNAL;
    after_blit.dstSubpass = 0;
    after_blit.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    after_blit.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    after_blit.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT;
    after_blit.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    rp.attachmentCount = 1;
    rp.pAttachments = &attachment;
    rp.subpassCount = 1;
    rp.pSubpasses = &subpass;
    rp.dependencyCount = 1;
    rp.pDependencies = &after_blit;
    VK_CHECK(vkCreateRenderPass(ctx.device, &rp, nullptr, &render_pass_));
    create_framebuffers(swapchain);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the user's folder
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx.instance;
    info.PhysicalDevice = ctx.physical_device;
    info.Device = ctx.device;
    info.QueueFamily = ctx.queue_family;
    info.Queue = ctx.queue;
    info.DescriptorPool = pool_;
    info.MinImageCount = swapchain.min_image_count();
    info.ImageCount = uint32_t(swapchain.images().size());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = check_imgui_result;
    ImGui_ImplVulkan_Init(&info, render_pass_);

    gpu::CommandRunner upload(ctx);
    ImGui_ImplVulkan_CreateFontsTexture(upload.begin());
    upload.submit_and_wait();
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Overlay::~Overlay() {
    vkDeviceWaitIdle(ctx_.device);
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    destroy_framebuffers();
    vkDestroyRenderPass(ctx_.device, render_pass_, nullptr);
    vkDestroyDescriptorPool(ctx_.device, pool_, nullptr);
}

void Overlay::create_framebuffers(const gpu::Swapchain& swapchain) {
    for (VkImageView view : swapchain.views()) {
        VkFramebufferCreateInfo fb{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        fb.renderPass = render_pass_;
        fb.attachmentCount = 1;
        fb.pAttachments = &view;
        fb.width = swapchain.extent().width;
        fb.height = swapchain.extent().height;
        fb.layers = 1;
        VK_CHECK(vkCreateFramebuffer(ctx_.device, &fb, nullptr, &framebuffers_.emplace_back()));
    }
}

void Overlay::destroy_framebuffers() {
    for (VkFramebuffer fb : framebuffers_) vkDestroyFramebuffer(ctx_.device, fb, nullptr);
    framebuffers_.clear();
}

void Overlay::swapchain_recreated(const gpu::Swapchain& swapchain) {
    destroy_framebuffers();
    create_framebuffers(swapchain);
    ImGui_ImplVulkan_SetMinImageCount(swapchain.min_image_count());
}

bool Overlay::over_panel(double x, double y) const {
    return x >= panel_[0] && x < panel_[2] && y >= panel_[1] && y < panel_[3];
}
bool Overlay::wants_keyboard() const { return ImGui::GetIO().WantTextInput; }

void Overlay::record(VkCommandBuffer cmd, uint32_t index, VkExtent2D extent, const OverlayText& text,
                     const OverlayControls& controls, const std::vector<int>& pressed, std::vector<PanelEdit>& edits,
                     bool shown) {
    history_.push_back(float(text.frame_ms));
    while (history_.size() > 240) history_.pop_front();
    const std::vector<float> graph(history_.begin(), history_.end());

    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    // ImGui 1.86 keeps only whether a key is down when its frame starts: a key pressed and released
    // within one frame (Enter, typed quickly, in a frame of 100 ms) would never reach a text field.
    // Each key pressed since the last frame is down for this one; its release is already recorded.
    ImGuiIO& io = ImGui::GetIO();
    for (int key : pressed)
        if (key >= 0 && key < int(IM_ARRAYSIZE(io.KeysDown))) io.KeysDown[key] = true;
    // The panel's size follows the window's height (720 rows: ImGui's own size), so that it covers
    // about the same share of a small window as of a large one, no smaller than stays readable.
    const float scale = std::clamp(float(extent.height) / 720.0f, 0.75f, 2.0f);
    ImGui::GetIO().FontGlobalScale = scale;
    ImGui::NewFrame();
    std::fill(std::begin(panel_), std::end(panel_), 0.0f);
    if (shown) {
        ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.75f);
        ImGui::Begin("shadelab", nullptr, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoFocusOnAppearing);
        ImGui::TextUnformatted(text.title.c_str());
        draw_controls(controls, edits, 150 * scale);  // where the warning below cannot move it
        if (!text.slow.empty()) ImGui::TextColored(ImVec4(1.0f, 0.65f, 0.2f, 1.0f), "%s", text.slow.c_str());
        for (const std::string& line : text.lines) ImGui::TextUnformatted(line.c_str());
        if (text.legend) draw_legend(*text.legend, 240 * scale);
        ImGui::Separator();
        // Until the first frame has finished, there are no times to show (not 0.00 ms).
        if (text.passes_ms.empty()) ImGui::Text("waiting for frame %d's GPU times", text.waiting_for);
        for (const auto& [name, ms] : text.passes_ms) ImGui::Text("%-12s %9.2f ms", name.c_str(), ms);
        if (!text.passes_ms.empty()) ImGui::Text("%-12s %9.2f ms", "frame (GPU)", text.frame_ms);
        ImGui::PlotLines("##frame", graph.data(), int(graph.size()), 0, "frame ms", 0.0f, FLT_MAX,
                         ImVec2(240 * scale, 48 * scale));
        if (!text.message.empty()) ImGui::TextWrapped("%s", text.message.c_str());
        // Inside the window after any resize, its title bar within reach: the top left corner no
        // farther than the window's size allows, and never above or left of it (ImGui keeps only
        // a few pixels of a window on screen).
        const ImVec2 at = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
        const ImVec2 inside(std::max(0.0f, std::min(at.x, float(extent.width) - size.x)),
                            std::max(0.0f, std::min(at.y, float(extent.height) - size.y)));
        if (inside.x != at.x || inside.y != at.y) ImGui::SetWindowPos(inside);
        panel_[0] = inside.x, panel_[1] = inside.y, panel_[2] = inside.x + size.x, panel_[3] = inside.y + size.y;
        ImGui::End();
    }
    ImGui::Render();

    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = render_pass_;
    begin.framebuffer = framebuffers_.at(index);
    begin.renderArea.extent = extent;
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
}

}  // namespace viewer
