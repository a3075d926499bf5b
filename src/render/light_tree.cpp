#include "render/light_tree.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>

#include "gpu/context.h"
#include "gpu/vk_check.h"
#include "render/light_buffer.h"
#include "scene/area_lights.h"

namespace render {
namespace {

// A bound in float: the nearest float at or above `x` (x >= 0).
float rounded_up(double x) {
    const float out = float(x);
    return double(out) < x ? std::nextafter(out, 3.4e38f) : out;
}
glm::vec3 rounded_up(glm::dvec3 x) { return {rounded_up(x.x), rounded_up(x.y), rounded_up(x.z)}; }
// The nearest float at or below `x`.
float rounded_down(double x) {
    const float out = float(x);
    return double(out) > x ? std::nextafter(out, -3.4e38f) : out;
}

// The cone of the emitter normals of node's lights (GpuNodeCone), and the type its representative
// takes: an oriented light of the cone's axis where every light is oriented (the axis quantised as
// a light's normal, so that the representative's normal lies in the cone), else a plain one. The
// half-angle's cosine rounds down: the cone holds every normal.
struct NodeCone {
    shared::GpuNodeCone cone;
    float type;
};
NodeCone normal_cone(const std::vector<scene::PointLight>& lights, const uint32_t* index, uint32_t count) {
    glm::dvec3 sum(0.0);
    bool isotropic = false, oriented = false;
    for (uint32_t i = 0; i < count; ++i) {
        const scene::PointLight& l = lights[index[i]];
        if (l.normal)
            sum += *l.normal, oriented = true;
        else
            isotropic = true;
    }
    if (!oriented) return {{glm::vec4(0.0f, 0.0f, 0.0f, float(CONE_ISOTROPIC))}, float(LIGHT_POINT)};
    // Lights of both kinds, or normals that cancel: any direction.
    if (isotropic || glm::length(sum) < 1e-9) return {{glm::vec4(0.0f, 0.0f, 0.0f, float(CONE_ANY))}, float(LIGHT_POINT)};
    scene::PointLight axis;
    // Lights that all face one way (a planar emitter's samples): a cone of exactly 1, which the
    // cut may take with its Taylor estimate; no wider cone rounds to 1.
    const glm::dvec3 first = *lights[index[0]].normal;
    if (std::all_of(index, index + count, [&](uint32_t i) { return *lights[i].normal == first; })) {
        axis.normal = first;
        return {{glm::vec4(glm::vec3(first), 1.0f)}, point_light_type(axis)};
    }
    axis.normal = scene::quantized_normal(glm::normalize(sum));
    double least = 1.0;
    for (uint32_t i = 0; i < count; ++i) least = std::min(least, glm::dot(*axis.normal, *lights[index[i]].normal));
    return {{glm::vec4(glm::vec3(*axis.normal), rounded_down(std::max(least - 1e-6, -1.0)))}, point_light_type(axis)};
}

struct TreeBuilder {
    const std::vector<glm::vec3>& position;  // float, camera-relative: what the GPU holds
    const std::vector<scene::PointLight>& lights;
    std::vector<uint32_t> order;     // light indices, permuted by the splits
    shared::GpuTreeNode* nodes;      // 2 x leaf_base, zeroed
    shared::GpuNodeSpread* spreads;  // leaf_base, zeroed
    shared::GpuNodeCone* cones;      // leaf_base, where some light is oriented; else null
    uint32_t* leaf_lights;           // leaf_base, no_light where empty; or null
    uint32_t leaf_base;

    // Node k holds order[first, last); its subtree has `slots` leaves (a power of two).
    void build(uint32_t k, uint32_t first, uint32_t last, uint32_t slots) {
        if (first == last) return;  // empty: the zero node (count 0)
        if (slots == 1 && leaf_lights) leaf_lights[k - leaf_base] = order[first];
        if (slots > 1) {
            glm::vec3 lo(3e38f), hi(-3e38f);
            for (uint32_t i = first; i < last; ++i) {
                lo = glm::min(lo, position[order[i]]);
                hi = glm::max(hi, position[order[i]]);
            }
            const glm::vec3 extent = hi - lo;
            const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
            // The first half takes ceil(n / 2), which fits in its slots / 2 since n <= slots; ties
            // broken by index, so the tree is the same on every standard library.
            const uint32_t middle = first + (last - first + 1) / 2;
            std::nth_element(
                order.begin() + first, order.begin() + middle, order.begin() + last, [&](uint32_t a, uint32_t b) {
                    return position[a][axis] != position[b][axis] ? position[a][axis] < position[b][axis] : a < b;
                });
            build(2 * k, first, middle, slots / 2);
            build(2 * k + 1, middle, last, slots / 2);
        }
        summarise(k, first, last);
    }

    void summarise(uint32_t k, uint32_t first_index, uint32_t last) {
        glm::vec3 lo(3e38f), hi(-3e38f);
        glm::dvec3 color(0.0), weighted(0.0), plain(0.0);
        double weight = 0, reach = 0, shortest = HUGE_VAL;
        bool limited = false, unlimited = false;
        for (uint32_t i = first_index; i < last; ++i) {
            const uint32_t l = order[i];
            lo = glm::min(lo, position[l]);
            hi = glm::max(hi, position[l]);
            color += lights[l].color;
            const double w = lights[l].color.r + lights[l].color.g + lights[l].color.b;
            weighted += w * glm::dvec3(position[l]);
            plain += glm::dvec3(position[l]);
            weight += w;
            if (lights[l].range)
                reach = std::max(reach, *lights[l].range), shortest = std::min(shortest, *lights[l].range), limited = true;
            else
                unlimited = true;
        }
        const uint32_t count = last - first_index;
        // The centroid of the lights weighted by intensity (where it rounds out of the box, the
        // nearest point of the box): the error bound holds wherever in the box it lies.
        const glm::dvec3 centre = weight > 0 ? weighted / weight : plain / double(count);
        const glm::vec3 representative = count == 1 ? position[order[first_index]] : glm::clamp(glm::vec3(centre), lo, hi);
        // The moments about the representative (GpuNodeSpread): a second pass, since moments
        // summed in the first would cancel to noise far from the origin.
        shared::GpuNodeSpread spread{};
        if (count > 1) {
            glm::dvec3 first[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
            glm::dvec3 diagonal[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
            glm::dvec3 off[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
            glm::dvec3 third(0.0);
            for (uint32_t i = first_index; i < last; ++i) {
                const uint32_t l = order[i];
                const glm::dvec3 d = glm::dvec3(position[l]) - glm::dvec3(representative);
                const double d2 = glm::dot(d, d);
                for (int ch = 0; ch < 3; ++ch) {
                    const double c = lights[l].color[ch];
                    first[ch] += c * d;
                    diagonal[ch] += c * d * d;
                    off[ch] += c * glm::dvec3(d.x * d.y, d.x * d.z, d.y * d.z);
                }
                third += lights[l].color * (d2 * std::sqrt(d2));
            }
            // The rounding per unit of the channel's colour: a channel without light has moments
            // of exactly 0, and no rounding to bound.
            double first_rounding = 0, spread_rounding = 0;
            for (int ch = 0; ch < 3; ++ch) {
                const glm::vec3 f(first[ch]), dg(diagonal[ch]), of(off[ch]);
                spread.channel[2 * ch] = glm::vec4(dg, f.x);
                spread.channel[2 * ch + 1] = glm::vec4(of, f.y);
                spread.first_z[ch] = f.z;
                if (color[ch] <= 0) continue;
                first_rounding = std::max(first_rounding, glm::length(glm::dvec3(f) - first[ch]) / color[ch]);
                const glm::dvec3 e = glm::dvec3(dg) - diagonal[ch], o = glm::dvec3(of) - off[ch];
                spread_rounding = std::max(spread_rounding, std::sqrt(glm::dot(e, e) + 2.0 * glm::dot(o, o)) / color[ch]);
            }
            spread.first_z.w = rounded_up(first_rounding);
            spread.third = glm::vec4(rounded_up(third), rounded_up(spread_rounding));
        }
        // A light's range; a node's shortest (as float, as the GPU shades its light), the
        // representative's when the cut takes the node as one light.
        const float range = count == 1 ? float(lights[order[first_index]].range.value_or(0.0))
                            : limited  ? float(shortest)
                                       : 0.0f;
        const float reach_w = limited && unlimited ? float(TREE_REACH_MIXED)
                              : limited            ? float(reach)
                                                   : float(TREE_REACH_UNLIMITED);
        // A leaf is its light; a node of oriented lights only is taken as one of its cone's axis.
        float type = count == 1 ? point_light_type(lights[order[first_index]]) : float(LIGHT_POINT);
        if (k < leaf_base && cones) {
            const NodeCone c = normal_cone(lights, order.data() + first_index, count);
            cones[k] = c.cone;
            if (count > 1) type = c.type;
        }
        nodes[k] = {glm::vec4(representative, range), glm::vec4(glm::vec3(color), type), glm::vec4(lo, reach_w),
                    glm::vec4(hi, float(count))};
        if (k < leaf_base) spreads[k] = spread;
    }
};

uint32_t leaf_base_for(size_t lights) {
    uint32_t leaf_base = 1;
    while (leaf_base < lights) leaf_base *= 2;
    return leaf_base;
}

bool any_oriented(const std::vector<scene::PointLight>& lights) {
    return std::any_of(lights.begin(), lights.end(), [](const scene::PointLight& l) { return l.normal.has_value(); });
}

// Builds the tree of `lights` into `nodes` (2 x leaf_base_for(lights)), `spreads` and, where some
// light is oriented, `cones` (leaf_base_for(lights) each), all zeroed; where `leaf_lights` is not
// null, which light each leaf holds into it (leaf_base_for(lights), filled with no_light).
void build_tree_into(const std::vector<scene::PointLight>& lights, glm::dvec3 origin, shared::GpuTreeNode* nodes,
                     shared::GpuNodeSpread* spreads, shared::GpuNodeCone* cones, uint32_t* leaf_lights) {
    std::vector<glm::vec3> position(lights.size());
    for (size_t i = 0; i < lights.size(); ++i) position[i] = glm::vec3(lights[i].position - origin);
    const uint32_t leaf_base = leaf_base_for(lights.size());
    TreeBuilder b{position, lights, std::vector<uint32_t>(lights.size()), nodes, spreads, cones, leaf_lights, leaf_base};
    std::iota(b.order.begin(), b.order.end(), 0u);
    b.build(1, 0, uint32_t(lights.size()), leaf_base);
}

}  // namespace

LightTreeNodes build_light_tree(const std::vector<scene::PointLight>& lights, glm::dvec3 origin) {
    LightTreeNodes out;
    out.lights = uint32_t(lights.size());
    out.leaf_base = leaf_base_for(lights.size());
    out.nodes.resize(2 * size_t(out.leaf_base));
    out.spreads.resize(out.leaf_base);
    if (any_oriented(lights)) out.cones.resize(out.leaf_base);
    out.leaf_lights.assign(out.leaf_base, no_light);
    build_tree_into(lights, origin, out.nodes.data(), out.spreads.data(), out.cones.empty() ? nullptr : out.cones.data(),
                    out.leaf_lights.data());
    return out;
}

LightTree upload_light_tree(const gpu::Context& ctx, const scene::Scene& scene, glm::dvec3 origin) {
    LightTree out;
    out.lights = uint32_t(scene.point_lights.size());
    out.leaf_base = leaf_base_for(scene.point_lights.size());
    out.oriented = any_oriented(scene.point_lights);
    const uint64_t texels = TREE_NODE_TEXELS * 2 * uint64_t(out.leaf_base) +
                            (TREE_SPREAD_TEXELS + (out.oriented ? 1 : 0)) * uint64_t(out.leaf_base);
    if (texels > ctx.properties.limits.maxTexelBufferElements)
        throw gpu::VulkanError("the light tree of " + std::to_string(out.lights) + " lights exceeds what " +
                               ctx.device_name() + " holds in one texel buffer; use fewer lights");
    // One texel buffer: the nodes, then their spreads (node_spread in shaders/light_tree.glsl) and
    // cones (node_cone, only where some light is oriented), built where the device reads them
    // where it can (create_filled_buffer): one copy of the tree. Written once, walked by the cut
    // pass for every tile: device-local.
    const size_t node_bytes = 2 * size_t(out.leaf_base) * sizeof(shared::GpuTreeNode);
    const size_t spread_bytes = size_t(out.leaf_base) * sizeof(shared::GpuNodeSpread);
    const size_t cone_bytes = out.oriented ? size_t(out.leaf_base) * sizeof(shared::GpuNodeCone) : 0;
    // The refit binds the nodes and the spreads as a storage buffer each (light_tree_refit.comp).
    const uint64_t storage_range = ctx.properties.limits.maxStorageBufferRange;
    out.refittable = ctx.float64 && !out.oriented && node_bytes <= storage_range && spread_bytes <= storage_range &&
                     node_bytes % ctx.properties.limits.minStorageBufferOffsetAlignment == 0;
    std::vector<uint32_t> leaf_lights(out.refittable ? out.leaf_base : 0, no_light);
    // The refit writes it as a storage buffer (light_tree_refit.comp), the walks read its texels.
    const VkBufferUsageFlags usage =
        VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | (out.refittable ? VK_BUFFER_USAGE_STORAGE_BUFFER_BIT : 0);
    out.buffer = gpu::create_filled_buffer(
        ctx, node_bytes + spread_bytes + cone_bytes, usage, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, [&](void* memory) {
            const auto start = std::chrono::steady_clock::now();
            char* bytes = static_cast<char*>(memory);
            build_tree_into(
                scene.point_lights, origin, reinterpret_cast<shared::GpuTreeNode*>(bytes),
                reinterpret_cast<shared::GpuNodeSpread*>(bytes + node_bytes),
                out.oriented ? reinterpret_cast<shared::GpuNodeCone*>(bytes + node_bytes + spread_bytes) : nullptr,
                leaf_lights.empty() ? nullptr : leaf_lights.data());
            out.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        });
    out.view = gpu::create_texel_view(ctx, out.buffer, VK_FORMAT_R32G32B32A32_SFLOAT);
    if (out.refittable) {
        out.leaf_lights = gpu::upload_buffer(ctx, std::move(leaf_lights), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                             VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
        const size_t records = std::max<size_t>(1, 2 * size_t(out.leaf_base >> TREE_REFIT_DIRECT_HEIGHT));
        out.moments = gpu::create_buffer(ctx, records * TREE_REFIT_RECORD * sizeof(double),
                                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::BufferMemory::gpu_only);
    }
    return out;
}

}  // namespace render
