#version 460
#extension GL_GOOGLE_include_directive : require
// Culling, step 2 of 3: per coarse tile (COARSE_TILE_TILES x COARSE_TILE_TILES tiles), the lights
// whose range touches the box around its tiles' boxes, in ascending order. One invocation per
// coarse tile loops over the lights: the list is ordered without any prefix sum or barrier. The
// lights come in ranges of at most LIGHTS_PER_DISPATCH (llvmpipe's loop limit), one dispatch
// each, in order: each range appends to the list the ranges before it left.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = CULL_GROUP, local_size_y = CULL_GROUP) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, std430) readonly buffer Bounds { TileBounds tile_bounds[]; };
layout(set = 0, binding = 2) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 3, std430) buffer CoarseCounts { uint coarse_count[]; };  // > capacity: overflowed
layout(set = 0, binding = 4, std430) writeonly buffer CoarseLights { uint coarse_light[]; };  // TILE_LIGHT_CAPACITY per coarse tile
layout(push_constant) uniform RangeBlock { LightRange range; };  // z = 1: the list starts empty

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 coarse_tiles = (tiles + (COARSE_TILE_TILES - 1)) / COARSE_TILE_TILES;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= coarse_tiles.x || id.y >= coarse_tiles.y) return;

    vec3 lo = vec3(3.0e38), hi = vec3(-3.0e38);
    uvec2 first = id * COARSE_TILE_TILES;
    uvec2 end = min(first + COARSE_TILE_TILES, tiles);
    for (uint y = first.y; y < end.y; ++y)
        for (uint x = first.x; x < end.x; ++x)
            for (int k = 0; k < CULL_SLICES; ++k) {
                lo = min(lo, tile_bounds[y * tiles.x + x].lo[k].xyz);
                hi = max(hi, tile_bounds[y * tiles.x + x].hi[k].xyz);
            }

    uint coarse = id.y * coarse_tiles.x + id.x;
    uint listed = range.range.z != 0u ? 0u : coarse_count[coarse];
    uint range_end = min(light_count(frame), range.range.y);
    if (all(lessThanEqual(lo, hi)))  // some surface under this coarse tile
        for (uint i = range.range.x; i < range_end && listed <= TILE_LIGHT_CAPACITY; ++i) {
            vec4 color_type = spec_oriented && oriented_lights(frame) ? texelFetch(lights, int(2u * i + 1u)) : vec4(0.0);
            if (!light_lights_box(texelFetch(lights, int(2u * i)), color_type, lo, hi)) continue;
            if (listed < TILE_LIGHT_CAPACITY) coarse_light[coarse * TILE_LIGHT_CAPACITY + listed] = i;
            ++listed;  // stops at capacity + 1: the mark of an overflowed list
        }
    coarse_count[coarse] = listed;
}
