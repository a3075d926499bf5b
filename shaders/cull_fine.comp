#version 460
#extension GL_GOOGLE_include_directive : require
// Culling, step 3 of 3: per tile, the lights of its coarse tile's list (or, where that list
// overflowed, all lights) whose range touches one of the tile's slice boxes, copied (position,
// colour, range) into the list pool, in ascending order.
// Where a coarse list overflowed, the candidates are every light: more than one dispatch may walk
// within llvmpipe's loop limit, so the step is split over light ranges (FineCullStep): first
// every range counts, then every range copies. With one range, one dispatch does both.
// A workgroup is one coarse tile and an invocation one of its tiles: every invocation walks the
// same coarse list, so the loop is uniform and its fetches are the same address in every lane.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = COARSE_TILE_TILES, local_size_y = COARSE_TILE_TILES) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, std430) readonly buffer Bounds { TileBounds tile_bounds[]; };
layout(set = 0, binding = 2) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 3, std430) readonly buffer CoarseCounts { uint coarse_count[]; };
layout(set = 0, binding = 4) uniform usamplerBuffer coarse_light;  // TILE_LIGHT_CAPACITY per coarse tile
layout(set = 0, binding = 5, std430) buffer Lists { TileList tile_list[]; };  // w: count, then copy cursor
layout(set = 0, binding = 6, std430) writeonly buffer ListPool { vec4 pool[]; };  // two texels per entry
layout(set = 0, binding = 7, std430) buffer PoolUse { uint pool_used; };  // zeroed before the pass
layout(push_constant) uniform StepBlock { FineCullStep step; };

vec3 lo[CULL_SLICES], hi[CULL_SLICES];

// Takes `count` entries of the pool; false when fewer are left (nothing is taken then, so the
// counter never passes the pool's size nor wraps around, whatever the tiles ask for).
bool allocate(uint count, out uint offset) {
    uint entries = uint(pool.length()) / 2u;
    offset = atomicAdd(pool_used, 0u);  // an atomic read: other invocations are allocating
    while (true) {
        if (count > entries - offset) return false;
        uint seen = atomicCompSwap(pool_used, offset, offset + count);
        if (seen == offset) return true;
        offset = seen;
    }
}

// Light i: its texels, and whether it lights some point of the tile's slices.
bool reaches_tile(uint i) {
    vec4 position_range = texelFetch(lights, int(2u * i));
    vec4 color_type = spec_oriented && oriented_lights(frame) ? texelFetch(lights, int(2u * i + 1u)) : vec4(0.0);
    bool reaches = false;
    for (int k = 0; k < CULL_SLICES; ++k)
        reaches = reaches || light_lights_box(position_range, color_type, lo[k], hi[k]);
    return reaches;
}

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 id = gl_GlobalInvocationID.xy;
    bool in_image = id.x < tiles.x && id.y < tiles.y;
    uint tile = id.y * tiles.x + id.x;
    uint coarse = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    bool has_surface = false;
    for (int k = 0; k < CULL_SLICES; ++k) {
        lo[k] = in_image ? tile_bounds[tile].lo[k].xyz : vec3(3.0e38);
        hi[k] = in_image ? tile_bounds[tile].hi[k].xyz : vec3(-3.0e38);
        has_surface = has_surface || all(lessThanEqual(lo[k], hi[k]));
    }
    // An overflowed coarse list only costs this step time: its tiles test every light instead.
    // A tile without surface lists nothing (not even the lights that reach everywhere).
    bool every_light = coarse_count[coarse] > TILE_LIGHT_CAPACITY;
    uint candidates = !has_surface ? 0u : every_light ? light_count(frame) : coarse_count[coarse];
    int base = int(coarse * TILE_LIGHT_CAPACITY);
    uint first = step.candidates.range.x, end = min(candidates, step.candidates.range.y);
    bool first_range = step.candidates.range.z != 0u;
    uvec4 stored = in_image ? tile_list[tile].list : uvec4(0u);  // what the previous dispatch left

    // Count first, then take that much room in the pool, then copy: the lists of all tiles share
    // one pool sized to the device, not a fixed capacity per tile.
    uint listed = 0u;  // over the ranges counted so far
    if ((step.phase.x & CULL_COUNT) != 0u) {
        listed = first_range ? 0u : stored.w;
        for (uint k = first; k < end; ++k) {
            uint i = every_light ? k : texelFetch(coarse_light, base + int(k)).x;
            listed += reaches_tile(i) ? 1u : 0u;
        }
        if ((step.phase.x & CULL_COPY) == 0u) {
            if (in_image) tile_list[tile].list.w = listed;
            return;
        }
    } else {
        listed = stored.w;  // the count phase's total, read by the first copy range
    }

    uvec4 list = stored;  // a later copy range: w is where the previous range stopped
    if (first_range) {
        uint offset = 0u;
        bool fits = listed == 0u || allocate(listed, offset);
        list = fits ? uvec4(offset, listed, TILE_LIST_POOL, offset)
                    : every_light ? uvec4(0u, light_count(frame), TILE_LIST_ALL, 0u)
                                  : uvec4(uint(base), candidates, TILE_LIST_COARSE, 0u);
    }
    if (list.z == TILE_LIST_POOL) {
        uint slot = list.w;
        for (uint k = first; k < end; ++k) {
            uint i = every_light ? k : texelFetch(coarse_light, base + int(k)).x;
            if (!reaches_tile(i)) continue;
            pool[2u * slot] = texelFetch(lights, int(2u * i));
            pool[2u * slot + 1u] = texelFetch(lights, int(2u * i + 1u));
            ++slot;
        }
        list.w = slot;
    }
    if (in_image) tile_list[tile].list = list;
}
