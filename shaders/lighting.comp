#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Lighting pass: reads the G-buffer and evaluates the model (phong.glsl) per pixel, over every
// light (deferred-naive) or over the tile's list from the culling pass (deferred, SPEC_TILED) or
// the light cut pass (deferred-tree), where a pixel may also walk the light tree itself.
#include "shared.h"
#include "phong.glsl"

#include "gbuffer_surface.glsl"  // bindings 1-4

layout(local_size_x = TILE_SIZE, local_size_y = TILE_SIZE) in;
layout(constant_id = SPEC_TILED) const bool spec_tiled = false;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 5) uniform samplerBuffer lights;  // GpuLight, two texels each
// Read as well as written: a pass split over light ranges (LightRange) adds each range to the last.
layout(set = 0, binding = 6, rgba32f) uniform image2D out_color;
layout(set = 0, binding = 7, std430) readonly buffer Lists { TileList tile_list[]; };
// The lights of every tile's list, copied by the culling pass: read in order, without an index
// (through a texel buffer: lavapipe reads those faster than storage buffers, which it scalarises).
layout(set = 0, binding = 8) uniform samplerBuffer pool;
layout(set = 0, binding = 9, std430) buffer Stats { TileStats tile_stats[]; };  // zeroed before the pass
layout(set = 0, binding = 10) uniform usamplerBuffer coarse_light;  // where the pool was full
layout(set = 0, binding = 11) uniform samplerBuffer nodes;  // the light tree (deferred-tree)
layout(push_constant) uniform StepBlock {
    LightRange range;
    TreeCut cut;  // deferred-tree: the tree's shape, for the pixels' own cuts; zero otherwise
};

#include "light_tree.glsl"

// Where a tile's cut did not fit (TILE_LIST_TREE), its pixel takes a cut of its own, as the light
// cut pass takes a tile's (light_cut.comp), with the pixel for the tile's surface, and shades it as
// it walks: each node it takes makes an error of at most OWN_CUT_ERROR_SHARE x E x a lower bound of
// the pixel's radiance, from the nodes of level OWN_CUT_BOUND_LEVEL. Then the parallel lights
// (after the point lights in the light buffer), one by one; as many of those as a tile's cut holds
// at most, so that every loop of the pixel stays under llvmpipe's limit (shared.h). False, with
// nothing added, where the walk visits more than CUT_VISITS nodes, or there are more parallel
// lights: the pixel is then shaded with every light.
bool shade_own_cut(Surface s, vec3 v, inout vec3 radiance, inout uint evaluated, inout uint reached) {
    if (cut.tree.z - cut.tree.y > CUT_CAPACITY) return false;
    TileSurface p = pixel_surface(s, v);
    vec3 lower = radiance_lower_bound(p, OWN_CUT_BOUND_LEVEL, frame);
    vec3 budget = OWN_CUT_ERROR_SHARE * frame.far_field.x * lower;
    vec3 sum = vec3(0.0);
    uint taken = 0u, in_range = 0u, visits = 0u;
    for (uint k = cut.tree.y > 0u ? 1u : 0u; k != 0u;) {
        if (++visits > CUT_VISITS) return false;
        vec4 color_type;
        vec3 slack;  // for cluster_scale, which an own cut does without
        uint judged = judge_node(p, k, budget, frame, color_type, slack);
        if (judged == NODE_REFINE) {  // the left child is walked first
            k = 2u * k;
            continue;
        }
        if (judged == NODE_TAKE) {
            // A node of more lights as its centroid alone: the second-order term of their spread
            // (cluster_scale), which a tile's cut adds, changed FLIP here by under 3% and cost a
            // quarter of the lighting time (docs/methods.md).
            sum += shade_light(s, v, node_texel(k, 0u), color_type, frame, in_range);
            ++taken;
        }
        k = next_after_subtree(k);
    }
    for (uint i = cut.tree.y; i < cut.tree.z; ++i)
        sum += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, in_range);
    radiance += sum;
    evaluated += taken + cut.tree.z - cut.tree.y;
    reached += in_range;
    return true;
}

// Adds entries [range.x, range.y) of the pixel's list (TileList.list): its tile's (pool or coarse
// list), or every light.
void shade_range(Surface s, vec3 v, uvec4 list, inout vec3 radiance, inout uint evaluated, inout uint reached) {
    uint end = min(list.y, range.range.y);
    if (list.z == TILE_LIST_POOL) {
        for (uint k = range.range.x; k < end; ++k) {
            int entry = int(2u * (list.x + k));
            radiance += shade_light(s, v, texelFetch(pool, entry), texelFetch(pool, entry + 1), frame, reached);
        }
    } else if (list.z == TILE_LIST_COARSE) {
        for (uint k = range.range.x; k < end; ++k) {
            int i = int(texelFetch(coarse_light, int(list.x + k)).x);
            radiance += shade_light(s, v, texelFetch(lights, 2 * i), texelFetch(lights, 2 * i + 1), frame, reached);
        }
    } else {  // all lights: the naive method, or a tile (or a pixel's own cut) that overflowed; exact
        for (uint i = range.range.x; i < end; ++i)
            radiance += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, reached);
    }
    evaluated += end > range.range.x ? end - range.range.x : 0u;
}

// Between the light ranges of one frame, a pixel's alpha in `out_color` says whether it took its
// own cut in the first range (which is then all of its light): the later ranges add nothing.
// The last range writes the coverage back.
#define ALPHA_OWN_CUT_TAKEN 2.0

vec4 shade_pixel(vec4 position, ivec2 pixel, uint tile, inout uint evaluated, inout uint reached, inout uint all_lights) {
    if (position.w == 0.0) return vec4(frame.modes.z != 0u ? frame.fog_color.rgb : frame.background.rgb, 0.0);
    Surface s = gbuffer_surface(position, pixel);

    float d;
    vec3 v = view_direction(s, frame, d);
    bool first = range.range.z != 0u, last = range.range.w != 0u;
    // The sum runs on from the previous range's, in the same order as one loop over the list would.
    vec4 previous = first ? vec4(0.0) : imageLoad(out_color, pixel);
    vec3 radiance = first ? shade_ambient(s, frame) : previous.rgb;
    uvec4 list = spec_tiled ? tile_list[tile].list : uvec4(0u, frame.modes.w, TILE_LIST_ALL, 0u);
    bool own_cut = list.z == TILE_LIST_TREE;
    bool own_cut_taken = own_cut && (first ? shade_own_cut(s, v, radiance, evaluated, reached)
                                           : previous.a == ALPHA_OWN_CUT_TAKEN);
    if (!own_cut_taken) shade_range(s, v, list, radiance, evaluated, reached);
    all_lights += own_cut && first && !own_cut_taken ? 1u : 0u;
    float alpha = !last && own_cut_taken ? ALPHA_OWN_CUT_TAKEN : position.w;
    return vec4(last ? apply_fog(radiance, d, frame) : radiance, alpha);
}

void main() {
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint evaluated = 0u, reached = 0u, covered = 0u, all_lights = 0u;
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x < int(frame.extent.x) && pixel.y < int(frame.extent.y)) {
        vec4 position = imageLoad(g_position, pixel);
        imageStore(out_color, pixel, shade_pixel(position, pixel, tile, evaluated, reached, all_lights));
        covered = position.w != 0.0 && range.range.z != 0u ? 1u : 0u;  // once, on the first range
    }
    // Counts per tile: summed in the subgroup, then one atomic per subgroup (no barrier, which
    // lavapipe would pay for at every invocation).
    uint e = subgroupAdd(evaluated), r = subgroupAdd(reached), c = subgroupAdd(covered), a = subgroupAdd(all_lights);
    if (subgroupElect()) {
        atomicAdd(tile_stats[tile].counts.x, e);
        atomicAdd(tile_stats[tile].counts.y, r);
        atomicAdd(tile_stats[tile].counts.z, c);
        atomicAdd(tile_stats[tile].counts.w, a);
    }
}
