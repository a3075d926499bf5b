#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Lighting pass: reads the G-buffer and evaluates the model (phong.glsl) per pixel, over every
// light (deferred-naive) or over the tile's list from the culling pass (deferred, SPEC_TILED) or
// the light cut pass (deferred-tree), where a pixel proves the cut's bound and, where it does not
// hold, walks the light tree itself.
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
// deferred-tree: each pixel's proven relative error bound (0 where exact); a 1x1 image otherwise.
layout(set = 0, binding = 12, r32f) uniform writeonly image2D out_error_bound;
// The tiles that go on past the first range (tiled methods): listed by the first through
// `Continuing`, read by the later ones through `Continued`, a read-only view of the same buffer.
// Two bindings, because a binding the shader may write counts as written by every dispatch it is
// bound to (the synchronisation validation's rule): the later ranges bind `Continuing` to a
// spare buffer (ContinuationBuffers), never to the one they read their size from.
layout(set = 0, binding = 13, std430) buffer Continuing {
    TileContinuation continuing;
    uint continuing_tile[];
};
layout(set = 0, binding = 14, std430) readonly buffer Continued {
    TileContinuation continued;
    uint continued_tile[];
};
layout(push_constant) uniform StepBlock {
    LightRange range;
    TreeCut cut;  // deferred-tree: the tree's shape, for the pixels' own cuts; zero otherwise
    uvec4 workgroups;  // x = 1: the later ranges of a tiled method, over the tiles listed in `continued`
};

// A pixel's own walks sum as they go: nothing to copy.
void cut_entry(uint i, vec4 position_range, vec4 color_type) {}

#include "light_tree.glsl"

// What a pixel's own walks may visit together: as many nodes as OWN_CUT_LIGHTS_PER_VISIT point
// lights, so that a walk that fails costs no more than about twice what every light costs, and at
// most OWN_CUT_VISITS (the loop limit).
uint own_cut_budget(uint point_lights) { return min(OWN_CUT_VISITS, point_lights / OWN_CUT_LIGHTS_PER_VISIT); }

// A pixel's own cut (deferred-tree), where its tile's did not fit or its bound does not hold at
// the pixel: the tree walked as the light cut pass walks a tile's (light_cut.comp), with the
// pixel for the tile's surface, summing each node's estimate and error bound as it goes, plus the
// parallel lights, one by one (as many of those as a tile's cut holds at most, so that every loop
// of the pixel stays under llvmpipe's limit, shared.h). `guess`: the tile's cut's sum at the
// pixel, or 0 where there is none and a first walk must guess. False, with nothing added, where
// the walks visit more nodes than own_cut_budget allows, the bound held in none (bound_holds), or
// there are more parallel lights: the pixel is then shaded with every light.
bool shade_own_cut(Surface s, vec3 v, vec3 guess, inout vec3 radiance, out vec3 bound, inout uint evaluated,
                   inout uint reached, inout uint visits) {
    bound = vec3(0.0);
    if (cut.lights - cut.point_lights > CUT_CAPACITY) return false;
    TileSurface p = pixel_surface(s, v);
    vec3 exact_part = radiance;
    uint in_range = 0u;
    for (uint i = cut.point_lights; i < cut.lights; ++i)
        exact_part += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, in_range);
    float error = tree_error(frame);
    uint budget = own_cut_budget(cut.point_lights);
    vec3 estimate;
    uint taken;
    if (all(equal(guess, vec3(0.0)))) {
        taken = walk_cut(p, s, v, vec3(0.0), CUT_GUESS_SHARE * error, false, 0u, budget, visits, budget, estimate,
                         bound);
        if (taken > budget) return false;
        evaluated += taken;
        guess = exact_part + estimate;
        if (bound_holds(guess, bound, frame)) {
            radiance = guess;
            reached += taken + in_range;
            return true;
        }
    }
    vec3 threshold = CUT_THRESHOLD * error * guess;
    for (int walk = 0; walk < OWN_CUT_WALKS; ++walk, threshold *= 0.25) {
        taken = walk_cut(p, s, v, threshold, 0.0, false, 0u, budget, visits, budget, estimate, bound);
        if (taken > budget) return false;
        evaluated += taken;
        if (bound_holds(exact_part + estimate, bound, frame)) {
            radiance = exact_part + estimate;
            reached += taken + in_range;
            return true;
        }
    }
    return false;
}

// The tile's cut from the pool (deferred-tree): lights as shade_light shades them, nodes of more
// lights as shade_cluster.
vec3 shade_tile_cut(Surface s, vec3 v, uvec4 list, inout uint reached) {
    vec3 sum = vec3(0.0);
    for (uint k = 0u; k < list.y; ++k) {
        int entry = 2 * int(list.x + k);
        vec4 position_range = texelFetch(pool, entry), color_type = texelFetch(pool, entry + 1);
        if (color_type.w == float(LIGHT_CLUSTER)) {
            sum += shade_cluster(s, v, position_range, color_type, frame);
            reached += 1u;
        } else {
            sum += shade_light(s, v, position_range, color_type, frame, reached);
        }
    }
    return sum;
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

// Between the light ranges of one frame, a pixel's alpha in `out_color` says whether it goes on:
// ALPHA_CONTINUES, its list (or every light, where deferred-tree's cuts did not hold) runs past
// the range, and the sum so far is there without fog; anything else (its coverage), it is done,
// fog applied, and the later ranges leave it as it is.
#define ALPHA_CONTINUES -1.0

struct PixelCounts {
    uint evaluated, reached, all_lights, own_cut, visits;
};

// deferred-tree, the first range: the tile's cut where its bound holds at the pixel, else (from
// OWN_CUT_MIN_LIGHTS point lights on, where it costs less than every light) the pixel's own; true
// where either did, with `bound` its relative error bound.
bool shade_tree(Surface s, vec3 v, uvec4 list, uint tile, inout vec3 radiance, out float bound, inout PixelCounts n) {
    bound = 0.0;
    vec3 guess = vec3(0.0);
    if (list.z == TILE_LIST_POOL) {
        vec3 sum = radiance + shade_tile_cut(s, v, list, n.reached);
        n.evaluated += list.y;
        vec3 tile_bound = tile_list[tile].bound.rgb;
        if (bound_holds(sum, tile_bound, frame)) {
            radiance = sum;
            bound = relative_bound(sum, tile_bound);
            return true;
        }
        guess = sum;
    }
    if (cut.point_lights < OWN_CUT_MIN_LIGHTS) {
        n.all_lights += 1u;
        return false;
    }
    n.own_cut += 1u;
    vec3 own_bound;
    if (shade_own_cut(s, v, guess, radiance, own_bound, n.evaluated, n.reached, n.visits)) {
        bound = relative_bound(radiance, own_bound);
        return true;
    }
    n.all_lights += 1u;
    return false;
}

// The pixel's value after this range, or false where an earlier range finished it.
bool shade_pixel(ivec2 pixel, uint tile, inout PixelCounts n, out vec4 color, out float bound, out bool continues) {
    bound = 0.0;
    continues = false;
    bool first = range.range.z != 0u, last = range.range.w != 0u;
    vec4 previous = first ? vec4(0.0) : imageLoad(out_color, pixel);
    if (!first && previous.a != ALPHA_CONTINUES) return false;
    vec4 position = imageLoad(g_position, pixel);
    if (position.w == 0.0) {
        color = vec4(fog_enabled(frame) ? frame.fog_color.rgb : frame.background.rgb, 0.0);
        return true;
    }
    Surface s = gbuffer_surface(position, pixel);

    float d;
    vec3 v = view_direction(s, frame, d);
    // The sum runs on from the previous range's, in the same order as one loop over the list would.
    vec3 radiance = first ? shade_ambient(s, frame) : previous.rgb;
    uvec4 list = spec_tiled ? tile_list[tile].list : uvec4(0u, light_count(frame), TILE_LIST_ALL, 0u);
    bool tree = cut.leaf_base > 0u && list.z != TILE_LIST_ALL;
    // A pixel that goes on past the first range is one whose cut did not hold.
    bool tree_done = tree && first && shade_tree(s, v, list, tile, radiance, bound, n);
    if (tree && !tree_done) list = uvec4(0u, cut.lights, TILE_LIST_ALL, 0u);  // every light, exactly
    if (!tree_done) shade_range(s, v, list, radiance, n.evaluated, n.reached);
    continues = !tree_done && !last && list.y > range.range.y;
    color = continues ? vec4(radiance, ALPHA_CONTINUES) : vec4(apply_fog(radiance, d, frame), position.w);
    return true;
}

void main() {
    bool first = range.range.z != 0u;
    uint tiles_x = (frame.extent.x + TILE_SIZE - 1u) / TILE_SIZE;
    uint tile = workgroups.x != 0u ? continued_tile[gl_WorkGroupID.x] : gl_WorkGroupID.y * tiles_x + gl_WorkGroupID.x;
    ivec2 pixel = ivec2(uvec2(tile % tiles_x, tile / tiles_x) * TILE_SIZE + gl_LocalInvocationID.xy);
    PixelCounts n = PixelCounts(0u, 0u, 0u, 0u, 0u);
    uint covered = 0u;
    bool continues = false;
    if (pixel.x < int(frame.extent.x) && pixel.y < int(frame.extent.y)) {
        vec4 color;
        float bound;
        if (shade_pixel(pixel, tile, n, color, bound, continues)) imageStore(out_color, pixel, color);
        // Written once, on the first range, by the method that bounds its error.
        if (cut.leaf_base > 0u && first) imageStore(out_error_bound, pixel, vec4(bound));
        covered = first && color.a != 0.0 ? 1u : 0u;  // once, on the first range
    }
    // The first range lists its tile, once (whichever subgroup comes first), where a pixel goes on.
    if (spec_tiled && first && subgroupOr(continues ? 1u : 0u) != 0u && subgroupElect() &&
        atomicCompSwap(tile_stats[tile].continued, 0u, 1u) == 0u)
        continuing_tile[atomicAdd(continuing.dispatch.x, 1u)] = tile;
    // Counts per tile: summed in the subgroup, then one atomic per subgroup (no barrier, which
    // lavapipe would pay for at every invocation).
    uint e = subgroupAdd(n.evaluated), r = subgroupAdd(n.reached), c = subgroupAdd(covered);
    uint a = subgroupAdd(n.all_lights), o = subgroupAdd(n.own_cut), w = subgroupAdd(n.visits);
    if (subgroupElect()) {
        atomicAdd(tile_stats[tile].counts.x, e);
        atomicAdd(tile_stats[tile].counts.y, r);
        atomicAdd(tile_stats[tile].counts.z, c);
        atomicAdd(tile_stats[tile].counts.w, a);
        atomicAdd(tile_stats[tile].own_cut_pixels, o);
        atomicAdd(tile_stats[tile].own_cut_visits, w);
    }
}
