#include "render/light_buffer.h"

#include <bit>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "gpu/vk_check.h"
#include "model/phong.h"
#include "scene/area_lights.h"
#include "scene/lights.h"
#include "shared.h"

namespace render {

// One distance, three places that must agree: the shaders, the CPU model (written apart from the
// shaders on purpose) and the scene's range checks.
static_assert(model::min_light_distance == MIN_LIGHT_DISTANCE, "the model's MIN_LIGHT_DISTANCE");
static_assert(scene::min_light_range == MIN_LIGHT_DISTANCE, "the scene's shortest range");
static_assert(scene::normal_code_steps == NORMAL_CODE_STEPS, "the emitter normals' encoding");
// The largest code, added to the bits of LIGHT_ORIENTED, stays a finite float (exponent below 255).
static_assert(0x41800000u + uint64_t(NORMAL_CODE_STEPS) * NORMAL_CODE_STEPS < 0x7F000000u, "finite");

float point_light_type(const scene::PointLight& light) {
    if (!light.normal) return float(LIGHT_POINT);
    static_assert(std::bit_cast<uint32_t>(float(LIGHT_ORIENTED)) == 0x41800000u);
    return std::bit_cast<float>(std::bit_cast<uint32_t>(float(LIGHT_ORIENTED)) + scene::normal_code(*light.normal));
}

LightBuffer upload_lights(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin) {
    std::vector<shared::GpuLight> lights;
    for (const scene::PointLight& l : scene.point_lights)
        lights.push_back({glm::vec4(glm::vec3(l.position - origin), float(l.range.value_or(0.0))),
                          glm::vec4(glm::vec3(l.color), point_light_type(l))});
    for (const scene::DirectionalLight& l : scene.directional_lights)
        lights.push_back({glm::vec4(glm::vec3(-glm::normalize(l.direction)), 0.0f),
                          glm::vec4(glm::vec3(l.color), float(LIGHT_DIRECTIONAL))});
    // Two texels a light, in one texel buffer: the device bounds how many it may hold.
    const uint64_t texels = 2 * uint64_t(lights.size() + 1);
    if (texels > ctx.properties.limits.maxTexelBufferElements)
        throw gpu::VulkanError(std::to_string(lights.size()) + " lights exceed what " + ctx.device_name() +
                               " holds in one texel buffer (" +
                               std::to_string(ctx.properties.limits.maxTexelBufferElements / 2 - 1) + ")");
    LightBuffer out;
    out.count = uint32_t(lights.size());
    // One spare element: Vulkan forbids empty buffers, and the shader never reads past `count`.
    lights.push_back({});
    // Written once, read for every pixel (and vertex) by the culling, cut, lighting and forward
    // passes: device-local, through staging.
    out.buffer = gpu::upload_buffer(ctx, std::move(lights), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                                        VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    out.view = gpu::create_texel_view(ctx, out.buffer, VK_FORMAT_R32G32B32A32_SFLOAT);
    return out;
}

std::vector<shared::LightRange> light_ranges(uint32_t count) {
    std::vector<shared::LightRange> ranges;
    uint32_t first = 0;
    do {
        const uint32_t end = count - first > LIGHTS_PER_DISPATCH ? first + LIGHTS_PER_DISPATCH : count;
        ranges.push_back({{first, end, first == 0 ? 1u : 0u, end == count ? 1u : 0u}});
        first = end;
    } while (first < count);
    return ranges;
}

}  // namespace render
