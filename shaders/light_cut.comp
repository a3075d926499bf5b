#version 460
#extension GL_GOOGLE_include_directive : require
// Light tree, step 2 of 2: per tile, a cut of the light tree (docs/methods.md, "deferred-tree"):
// the nodes whose lights the lighting pass may take as one (summed colour at their centroid, scaled
// for their spread where the budget leaves room: cluster_scale), each refined until the error it
// can make at any point of the tile is at most E times a lower bound of the radiance of the
// tile's brightest pixel. Lights with a range are taken one by one (their window exactly), or
// skipped where they cannot reach the tile; parallel lights are added as they are. One
// invocation per tile walks the tree twice, depth first: the cut counted, then, with room taken
// in the list pool, copied there in the same order. A cut longer than CUT_CAPACITY, one whose
// walk visits more than CUT_VISITS nodes, or one that finds the pool full, is not taken: each
// pixel of the tile takes a cut of its own instead (TILE_LIST_TREE), or at E = 0 the tile is
// shaded with every light (TILE_LIST_ALL).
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

#include "light_tree.glsl"

TileSurface t;
// The tile's covered pixel nearest its middle (TileSurface.middle_*), seen from the camera along v:
// where the colour of a node of more lights is scaled for their spread (cluster_scale), for every
// pixel of the tile.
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

// Copies node k into the pool as an entry of the cut from entry `slot`, `points` entries long.
// A light: its position and range. A node of more lights: its slack and, as a negative range, its
// index, until scale_nodes. Those whose scale comes from their descendants (near the middle
// pixel, while the estimates last: `evaluations`) are placed from the back of the cut, the others
// from the front (`front`, `back`: how many each end holds), so that scale_nodes's lanes
// (neighbouring tiles) estimate descendants together. In walk order, a lane's estimates (sixteen
// a node, as measured) ran at nearly every entry for all eight lanes, wherever one of them had a
// near node there.
void copy_entry(uint k, vec3 slack, vec4 color_type, uint slot, uint points, inout uint front, inout uint back,
                inout uint evaluations) {
    vec4 held = node_texel(k, 0u);
    bool from_descendants = false;
    if (k < cut.tree.x) {
        float extent = distance(node_texel(k, 2u).xyz, node_texel(k, 3u).xyz);
        bool near = extent > CLUSTER_SCALE_RATIO * distance(held.xyz, centre.position);
        from_descendants = near && evaluations >= (1u << CLUSTER_SCALE_DEPTH);
        if (from_descendants) evaluations -= 1u << scale_depth(k, CLUSTER_SCALE_DEPTH);
        held = vec4(slack, -float(k));
    }
    uint entry = from_descendants ? slot + points - 1u - back++ : slot + front++;
    pool[2u * entry] = held;
    pool[2u * entry + 1u] = color_type;
}

// Walks the tree depth first and takes the cut; with `copy`, writes it from pool entry `slot`
// (`points` entries, as the count walk counted; `near` receives how many of them sit at the back,
// copy_entry). Returns the entries taken, or CUT_CAPACITY + 1 where the cut outgrew the capacity
// or the walk its visits. `budget`: the error a node may make, E x the lower bound of the
// brightest pixel's radiance. The same inputs take the same path: the copy walk takes what the
// count walk counted.
uint walk_tree(bool copy, uint slot, uint points, vec3 budget, out uint near) {
    near = 0u;
    if (cut.tree.y == 0u) return 0u;
    uint taken = 0u, visits = 0u, front = 0u, evaluations = CLUSTER_SCALE_EVALUATIONS;
    for (uint k = 1u; k != 0u;) {
        if (++visits > CUT_VISITS) return CUT_CAPACITY + 1u;
        vec4 color_type;
        vec3 slack;
        uint judged = judge_node(t, k, budget, frame, color_type, slack);
        if (judged == NODE_REFINE) {  // the left child is walked first
            k = 2u * k;
            continue;
        }
        if (judged == NODE_TAKE) {
            if (taken == CUT_CAPACITY) return CUT_CAPACITY + 1u;
            if (copy) copy_entry(k, slack, color_type, slot, points, front, near, evaluations);
            ++taken;
        }
        k = next_after_subtree(k);
    }
    return taken;
}

// Entry i of the pool, as copy_entry wrote it: a node of more lights gets its centroid back, and
// its colour scaled for the spread of its lights at the tile's middle pixel (cluster_scale),
// `depth` levels down (0: by its own spread's term).
void scale_entry(uint i, uint depth) {
    vec4 held = pool[2u * i];
    if (held.w >= 0.0) return;  // a light: its position and range
    uint k = uint(-held.w);
    vec4 color_type = pool[2u * i + 1u];
    color_type.rgb *= cluster_scale(t, centre, v, k, held.xyz, scale_depth(k, depth), frame);
    pool[2u * i] = node_texel(k, 0u);
    pool[2u * i + 1u] = color_type;
}

// Entries [slot, slot + points) of the pool: the front ones by their own spread's term, the `near`
// ones at the back from their descendants CLUSTER_SCALE_DEPTH levels down. Apart from the walk,
// so that the lanes (neighbouring tiles, each at its own place in its walk) scale in step: 9%
// less time in the cut pass (many_lights, 4096 lights, E = 0.3, 640x360).
void scale_nodes(uint slot, uint points, uint near) {
    for (uint i = slot; i < slot + points - near; ++i) scale_entry(i, 0u);
    for (uint i = slot + points - near; i < slot + points; ++i) scale_entry(i, CLUSTER_SCALE_DEPTH);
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
    uint parallel = cut.tree.z - cut.tree.y;
    uint taken = 0u;
    vec3 budget = vec3(0.0);
    if (lit) {
        // The reference: the greater of the brightest pixel's lower bound (tile_surface.comp,
        // over a quarter of the pixels, from the tree's third level) and the middle pixel's own,
        // from its seventh level, as a pixel's own cut bounds itself; each at most the brightest
        // pixel's radiance. The middle pixel's bound took the place of a first walk (the sum of
        // the least each node of a first cut gives the tile): tighter on many_lights, and 128
        // nodes instead of a cut.
        vec3 middle = radiance_lower_bound(pixel_surface(centre, v), OWN_CUT_BOUND_LEVEL, frame);
        budget = frame.far_field.x * max(t.radiance.rgb, middle);
        uint near;
        taken = walk_tree(false, 0u, 0u, budget, near);
        taken = taken + parallel > CUT_CAPACITY ? CUT_CAPACITY + 1u : taken + parallel;
    }
    uint offset = 0u;
    if (taken > CUT_CAPACITY || (taken > 0u && !allocate(taken, offset))) {
        // Each pixel of the tile then takes a cut of its own (lighting.comp), which its own
        // position bounds far tighter than the tile's boxes. At E = 0 that cut is every light one
        // by one, in more steps than the plain loop over them: the tile takes every light.
        uint kind = frame.far_field.x > 0.0 ? TILE_LIST_TREE : TILE_LIST_ALL;
        tile_list[tile].list = uvec4(0u, cut.tree.z, kind, 0u);
        return;
    }
    if (taken > 0u) {
        uint points = taken - parallel, near;
        walk_tree(true, offset, points, budget, near);
        scale_nodes(offset, points, near);
        for (uint i = 0u; i < parallel; ++i) {
            uint light = cut.tree.y + i;
            pool[2u * (offset + points + i)] = texelFetch(lights, int(2u * light));
            pool[2u * (offset + points + i) + 1u] = texelFetch(lights, int(2u * light + 1u));
        }
    }
    tile_list[tile].list = uvec4(offset, taken, TILE_LIST_POOL, taken);
}
