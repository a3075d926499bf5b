#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
// Culling pass: per 16x16 tile, the world-space box of the surface points it covers, and the
// list of lights whose range touches that box, in ascending light order (so that with every range
// unlimited the tiled sum runs in the same order as the all-lights loop).
#include "shared.h"
#include "phong.glsl"

// rgba32f or rgba16f: the G-buffer precision this variant reads (CMakeLists.txt compiles both).
#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

layout(local_size_x = TILE_SIZE / 2, local_size_y = TILE_SIZE / 2) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 2) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 3, std430) writeonly buffer TileCounts { uint tile_count[]; };  // > capacity: overflowed
layout(set = 0, binding = 4, std430) writeonly buffer TileLights { uint tile_light[]; };  // TILE_LIGHT_CAPACITY per tile

shared uint box_lo[3], box_hi[3];   // order-preserving encodings of floats, for atomicMin/Max
shared uint subgroup_total[CULL_THREADS];
shared uint listed;

// Maps floats to uints with the same order, so that integer atomics find float extremes.
uint ordered_bits(float f) {
    uint u = floatBitsToUint(f);
    return (u & 0x80000000u) != 0u ? ~u : u | 0x80000000u;
}
float from_ordered_bits(uint u) {
    return uintBitsToFloat((u & 0x80000000u) != 0u ? u & 0x7FFFFFFFu : ~u);
}

void main() {
    uint t = gl_LocalInvocationIndex;
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    if (t == 0u) {
        for (int c = 0; c < 3; ++c) { box_lo[c] = 0xFFFFFFFFu; box_hi[c] = 0u; }
        listed = 0u;
    }
    barrier();

    // The box of the tile's surface points: reduced in each subgroup, then one atomic per subgroup
    // (lavapipe runs shared-memory atomics one lane at a time).
    vec3 lo = vec3(3.0e38), hi = vec3(-3.0e38);
    for (int k = 0; k < 4; ++k) {
        ivec2 pixel = 2 * ivec2(gl_GlobalInvocationID.xy) + ivec2(k & 1, k >> 1);
        if (pixel.x >= int(frame.extent.x) || pixel.y >= int(frame.extent.y)) continue;
        vec4 p = imageLoad(g_position, pixel);
        if (p.w != 0.0) {
            lo = min(lo, p.xyz);
            hi = max(hi, p.xyz);
        }
    }
    lo = subgroupMin(lo);
    hi = subgroupMax(hi);
    if (subgroupElect()) {
        for (int c = 0; c < 3; ++c) {
            atomicMin(box_lo[c], ordered_bits(lo[c]));
            atomicMax(box_hi[c], ordered_bits(hi[c]));
        }
    }
    barrier();

    if (box_lo[0] > box_hi[0]) {  // no surface in this tile (the sentinel survived): nothing to shade
        if (t == 0u) tile_count[tile] = 0u;
        return;
    }
    lo = vec3(from_ordered_bits(box_lo[0]), from_ordered_bits(box_lo[1]), from_ordered_bits(box_lo[2]));
    hi = vec3(from_ordered_bits(box_hi[0]), from_ordered_bits(box_hi[1]), from_ordered_bits(box_hi[2]));

    uint light_count = frame.modes.w;
    for (uint chunk = 0u; chunk < light_count; chunk += CULL_CHUNK) {
        // Thread t tests 32 consecutive lights and keeps the hits as bits.
        uint first = chunk + 32u * t;
        uint hits = 0u;
        for (uint b = 0u; b < 32u && first + b < light_count; ++b) {
            uint i = first + b;
            if (light_reaches_box(texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), lo, hi))
                hits |= 1u << b;
        }
        // Exclusive prefix of the hit counts over the workgroup gives each thread its slots.
        uint n = bitCount(hits);
        uint within = subgroupExclusiveAdd(n);
        if (gl_SubgroupInvocationID == gl_SubgroupSize - 1u) subgroup_total[gl_SubgroupID] = within + n;
        barrier();
        uint slot = listed + within;
        for (uint k = 0u; k < gl_SubgroupID; ++k) slot += subgroup_total[k];
        for (uint bits = hits; bits != 0u; bits &= bits - 1u, ++slot)
            if (slot < TILE_LIGHT_CAPACITY) tile_light[tile * TILE_LIGHT_CAPACITY + slot] = first + uint(findLSB(bits));
        barrier();  // every thread has read `listed` and subgroup_total
        if (t == CULL_THREADS - 1u) {
            uint total = 0u;
            for (uint k = 0u; k < gl_NumSubgroups; ++k) total += subgroup_total[k];
            listed += total;
        }
        barrier();
        // Past capacity the lighting pass shades this tile with every light: stop counting.
        if (listed > TILE_LIGHT_CAPACITY) break;
    }
    if (t == 0u) tile_count[tile] = listed;
}
