#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
// Culling pass: per 16x16 tile, the surface points it covers are split by distance from the camera
// into CULL_SLICES slices, each with its box (camera-relative space); a light is listed when its
// range touches any slice's box. Slicing keeps a silhouette tile (a sphere in front of a far floor)
// from becoming one box that spans both. Lists are in ascending light order: a pixel sums the
// lights that reach it in the same order as the all-lights loop, so the two agree bit for bit.
#include "shared.h"
#include "phong.glsl"

// rgba32f or rgba16f: the G-buffer precision this variant reads (CMakeLists.txt compiles both).
#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

// Indices per tile list: TILE_LIGHT_CAPACITY, or fewer for images whose lists would not fit.
layout(constant_id = SPEC_TILE_CAPACITY) const uint spec_tile_capacity = TILE_LIGHT_CAPACITY;

layout(local_size_x = TILE_SIZE / 2, local_size_y = TILE_SIZE / 2) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 2) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 3, std430) writeonly buffer TileCounts { uint tile_count[]; };  // > capacity: overflowed
layout(set = 0, binding = 4, std430) writeonly buffer TileLights { uint tile_light[]; };  // spec_tile_capacity per tile

// Order-preserving encodings of floats, for atomicMin/Max.
shared uint depth_lo, depth_hi;
shared uint box_lo[CULL_SLICES][3], box_hi[CULL_SLICES][3];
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
        depth_lo = 0xFFFFFFFFu;
        depth_hi = 0u;
        for (int k = 0; k < CULL_SLICES; ++k)
            for (int c = 0; c < 3; ++c) { box_lo[k][c] = 0xFFFFFFFFu; box_hi[k][c] = 0u; }
        listed = 0u;
    }
    barrier();

    // Extremes are reduced in each subgroup, then one atomic per subgroup (lavapipe runs
    // shared-memory atomics one lane at a time).
    vec4 p[4];
    float d[4];
    float near = 3.0e38, far = -3.0e38;
    for (int k = 0; k < 4; ++k) {
        ivec2 pixel = 2 * ivec2(gl_GlobalInvocationID.xy) + ivec2(k & 1, k >> 1);
        p[k] = pixel.x < int(frame.extent.x) && pixel.y < int(frame.extent.y) ? imageLoad(g_position, pixel) : vec4(0.0);
        d[k] = distance(p[k].xyz, frame.camera_position.xyz);
        if (p[k].w != 0.0) {
            near = min(near, d[k]);
            far = max(far, d[k]);
        }
    }
    near = subgroupMin(near);
    far = subgroupMax(far);
    if (subgroupElect()) {
        atomicMin(depth_lo, ordered_bits(near));
        atomicMax(depth_hi, ordered_bits(far));
    }
    barrier();
    if (depth_lo > depth_hi) {  // no surface in this tile (the sentinel survived): nothing to shade
        if (t == 0u) tile_count[tile] = 0u;
        return;
    }
    near = from_ordered_bits(depth_lo);
    far = from_ordered_bits(depth_hi);
    float slices_per_unit = float(CULL_SLICES) / max(far - near, 1e-30);

    int slice_of[4];  // clamped as a float first: a huge ratio must not reach the int conversion
    for (int k = 0; k < 4; ++k)
        slice_of[k] = p[k].w == 0.0 ? -1 : int(clamp((d[k] - near) * slices_per_unit, 0.0, float(CULL_SLICES - 1)));
    // Loops over constants only, so that the compiler keeps everything in registers (a run-time
    // index into a local array puts it in memory on lavapipe).
    vec3 lo[CULL_SLICES], hi[CULL_SLICES];
    for (int slice = 0; slice < CULL_SLICES; ++slice) {
        lo[slice] = vec3(3.0e38);
        hi[slice] = vec3(-3.0e38);
        for (int k = 0; k < 4; ++k) {
            if (slice_of[k] != slice) continue;
            lo[slice] = min(lo[slice], p[k].xyz);
            hi[slice] = max(hi[slice], p[k].xyz);
        }
        lo[slice] = subgroupMin(lo[slice]);
        hi[slice] = subgroupMax(hi[slice]);
        if (subgroupElect()) {
            for (int c = 0; c < 3; ++c) {
                atomicMin(box_lo[slice][c], ordered_bits(lo[slice][c]));
                atomicMax(box_hi[slice][c], ordered_bits(hi[slice][c]));
            }
        }
    }
    barrier();
    // An empty slice keeps lo = +3e38, hi = -3e38: no light touches it. The tile's whole box
    // rejects most lights with one test before the slices are tried.
    vec3 tile_lo = vec3(3.0e38), tile_hi = vec3(-3.0e38);
    for (int k = 0; k < CULL_SLICES; ++k) {
        for (int c = 0; c < 3; ++c) {
            lo[k][c] = from_ordered_bits(box_lo[k][c]);
            hi[k][c] = from_ordered_bits(box_hi[k][c]);
        }
        tile_lo = min(tile_lo, lo[k]);
        tile_hi = max(tile_hi, hi[k]);
    }

    uint light_count = frame.modes.w;
    for (uint chunk = 0u; chunk < light_count; chunk += CULL_CHUNK) {
        // Thread t tests 32 consecutive lights and keeps the hits as bits.
        uint first = chunk + 32u * t;
        uint hits = 0u;
        for (uint b = 0u; b < 32u && first + b < light_count; ++b) {
            uint i = first + b;
            vec4 position_type = texelFetch(lights, int(2u * i)), color_range = texelFetch(lights, int(2u * i + 1u));
            bool reaches = false;
            if (light_reaches_box(position_type, color_range, tile_lo, tile_hi))
                for (int k = 0; k < CULL_SLICES; ++k) reaches = reaches || light_reaches_box(position_type, color_range, lo[k], hi[k]);
            if (reaches) hits |= 1u << b;
        }
        // Exclusive prefix of the hit counts over the workgroup gives each thread its slots.
        uint n = bitCount(hits);
        uint within = subgroupExclusiveAdd(n);
        uint subgroup_hits = subgroupAdd(n);  // not the last lane's prefix: a subgroup may be partial
        if (subgroupElect()) subgroup_total[gl_SubgroupID] = subgroup_hits;
        barrier();
        uint slot = listed + within;
        for (uint k = 0u; k < gl_SubgroupID; ++k) slot += subgroup_total[k];
        for (uint bits = hits; bits != 0u; bits &= bits - 1u, ++slot)
            if (slot < spec_tile_capacity) tile_light[tile * spec_tile_capacity + slot] = first + uint(findLSB(bits));
        barrier();  // every thread has read `listed` and subgroup_total
        if (t == CULL_THREADS - 1u) {
            uint total = 0u;
            for (uint k = 0u; k < gl_NumSubgroups; ++k) total += subgroup_total[k];
            listed += total;
        }
        barrier();
        // Past capacity the lighting pass shades this tile with every light: stop counting.
        if (listed > spec_tile_capacity) break;
    }
    if (t == 0u) tile_count[tile] = listed;
}
