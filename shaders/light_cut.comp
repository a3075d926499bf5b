#version 460
#extension GL_GOOGLE_include_directive : require
// Light tree, step 2 of 2: per tile, a cut of the light tree (docs/methods.md, "deferred-tree"):
// the nodes whose lights the lighting pass may take as one (judge_node in light_tree.glsl), each
// with an error bound that holds at every pixel of the tile, and the sum of those bounds, which
// the lighting pass proves within E at each pixel. The walks spend the bound as shared.h says
// (CUT_GUESS_SHARE): a first guess of the middle pixel's radiance, then walks at a threshold
// until the sum holds there with a margin. Lights with a range are bounded with their windows, or
// skipped where they cannot reach the tile; parallel lights are added as they are.
// The cut taken is walked once more, to copy it into the list pool. A cut longer than
// CUT_CAPACITY, one whose walks visit more than tile_walk_budget nodes, one whose sum does not
// hold within TILE_CUT_WALKS walks, or one that finds the pool full, is not taken: each pixel of
// the tile takes a cut of its own instead (TILE_LIST_TREE), or at E = 0 the tile is shaded with
// every light (TILE_LIST_ALL).
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = CULL_GROUP, local_size_y = CULL_GROUP) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, std430) readonly buffer Surfaces { TileSurface tile_surface[]; };
layout(set = 0, binding = 2) uniform samplerBuffer nodes;   // GpuTreeNode, then GpuNodeSpread (shared.h)
layout(set = 0, binding = 3) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 4, std430) buffer Lists { TileList tile_list[]; };
layout(set = 0, binding = 5, std430) buffer ListPool { vec4 pool[]; };  // two texels per entry
layout(set = 0, binding = 6, std430) buffer PoolUse { uint pool_used; };  // zeroed before the pass
layout(push_constant) uniform CutBlock { TreeCut cut; };

TileSurface t;
// The tile's covered pixel nearest its middle (tile_surface.comp), seen from the camera along v:
// the walk's measure of what a node gives the tile.
Surface centre;
vec3 v;

// Takes `count` entries of the pool; false when fewer are left (as cull_fine.comp).
bool allocate(uint count, out uint offset) {
    uint entries = uint(pool.length()) / 2u;
    offset = atomicAdd(pool_used, 0u);
    while (true) {
        if (count > entries - offset) return false;
        uint seen = atomicCompSwap(pool_used, offset, offset + count);
        if (seen == offset) return true;
        offset = seen;
    }
}

void cut_entry(uint i, vec4 position_range, vec4 color_type) {
    pool[2u * i] = position_range;
    pool[2u * i + 1u] = color_type;
}

#include "light_tree.glsl"

// TILE_WALK_VISITS_PER_LIGHT a point light (and the few nodes above a tree of one), within what
// the walks may each visit.
uint tile_walk_budget(uint point_lights) {
    return min((1u + uint(TILE_CUT_WALKS)) * TILE_WALK_VISITS, TILE_WALK_VISITS_PER_LIGHT * point_lights + 64u);
}

// The cut of the tile, from its first walk to the threshold whose bounds hold at the middle pixel
// with the margin; false where none does. `threshold`, `share`: the walk that gave it, to copy.
// The walks together visit at most tile_walk_budget nodes.
bool choose_cut(uint capacity, vec3 exact_part, out vec3 threshold, out float share, out uint taken, out vec3 bound) {
    float error = tree_error(frame);
    uint budget = tile_walk_budget(cut.point_lights), visits = 0u;
    threshold = vec3(0.0);
    share = CUT_GUESS_SHARE * error;
    vec3 estimate;
    taken = walk_cut(t, centre, v, threshold, share, false, 0u, capacity, visits, budget, estimate, bound);
    // A first cut that does not fit leaves the tile's near lights too many for a cut of its own,
    // whatever the threshold: the tile takes every light, without more walks.
    if (taken > capacity) return false;
    vec3 guess = exact_part + estimate;
    if (all(lessThanEqual(bound, TILE_CUT_MARGIN * error * (guess - bound)))) return true;
    share = 0.0;
    threshold = CUT_THRESHOLD * error * guess;
    for (int walk = 0; walk < TILE_CUT_WALKS; ++walk, threshold *= 0.25) {
        taken = walk_cut(t, centre, v, threshold, share, false, 0u, capacity, visits, budget, estimate, bound);
        if (taken > capacity) return false;  // a lower threshold only takes more, and the budget is spent
        if (all(lessThanEqual(bound, TILE_CUT_MARGIN * error * (exact_part + estimate - bound)))) return true;
    }
    return false;
}

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= tiles.x || id.y >= tiles.y) return;
    uint tile = id.y * tiles.x + id.x;
    t = tile_surface[tile];
    centre.position = t.middle_position.xyz;
    centre.normal = t.middle_normal.xyz;
    centre.albedo = t.middle_albedo.rgb;
    centre.specular = t.middle_specular.rgb;
    centre.shininess = t.middle_normal.w;
    float d;
    v = view_direction(centre, frame, d);
    // Without surface nothing is shaded; without a usable normal, no light reaches the surface.
    bool lit = all(lessThanEqual(t.lo.xyz, t.hi.xyz)) && all(lessThanEqual(t.normal_lo.xyz, t.normal_hi.xyz));
    uint parallel = cut.lights - cut.point_lights;
    uint taken = 0u;
    vec3 bound = vec3(0.0), threshold = vec3(0.0);
    float share = 0.0;
    bool chosen = !lit || cut.point_lights == 0u;  // nothing to walk: the parallel lights alone
    if (lit && parallel <= CUT_CAPACITY) {
        // What the middle pixel receives exactly: its ambient term and the parallel lights.
        vec3 exact_part = shade_ambient(centre, frame);
        uint reached = 0u;
        for (uint i = cut.point_lights; i < cut.lights; ++i)
            exact_part += shade_light(centre, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)),
                                      frame, reached);
        if (!chosen) chosen = choose_cut(CUT_CAPACITY - parallel, exact_part, threshold, share, taken, bound);
    }
    if (lit) taken = chosen ? taken + parallel : CUT_CAPACITY + 1u;
    uint offset = 0u;
    if (taken > CUT_CAPACITY || (taken > 0u && !allocate(taken, offset))) {
        // Each pixel of the tile then takes a cut of its own (lighting.comp), which its own
        // position bounds far tighter than the tile's boxes; where that costs more than every
        // light (OWN_CUT_MIN_LIGHTS), or at E = 0, where it is every light one by one in more
        // steps than the plain loop over them, the tile takes every light.
        uint kind = tree_error(frame) > 0.0 && cut.point_lights >= OWN_CUT_MIN_LIGHTS ? TILE_LIST_TREE : TILE_LIST_ALL;
        tile_list[tile].list = uvec4(0u, cut.lights, kind, 0u);
        tile_list[tile].bound = vec4(0.0);
        return;
    }
    if (taken > 0u) {
        uint points = taken - parallel, visits = 0u;
        vec3 estimate;
        walk_cut(t, centre, v, threshold, share, true, offset, points, visits, TILE_WALK_VISITS, estimate, bound);
        for (uint i = 0u; i < parallel; ++i) {
            uint light = cut.point_lights + i;
            pool[2u * (offset + points + i)] = texelFetch(lights, int(2u * light));
            pool[2u * (offset + points + i) + 1u] = texelFetch(lights, int(2u * light + 1u));
        }
    }
    tile_list[tile].list = uvec4(offset, taken, TILE_LIST_POOL, taken);
    tile_list[tile].bound = vec4(bound, 0.0);
}
