#version 460
#extension GL_GOOGLE_include_directive : require
// For tests/test_loop_limit.cpp: what llvmpipe's loop limiter leaves of the lighting pass's
// longest sequence of loops. Invocation 0 counts a plain loop asked for LLVMPIPE_LOOP_LIMIT + 1000
// iterations (where the limiter exists, it stops that one short). Invocation 1 runs, as a pixel of
// deferred-tree's lighting pass at its worst: loops of 2 x CUT_CAPACITY iterations (its tile's
// cut and its parallel lights), walk_cut over the whole tree with threshold 0 (every node refined,
// every light taken) and at most OWN_CUT_VISITS visits (its own cut's walks), then a loop of
// LIGHTS_PER_DISPATCH (every light of a first range). A loop the limiter stopped early shows as a
// count short of what was asked.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = 1) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1) uniform samplerBuffer nodes;  // the light tree
layout(set = 0, binding = 2, std430) writeonly buffer Results { uvec4 results[]; };
layout(push_constant) uniform CutBlock { TreeCut cut; };

void cut_entry(uint i, vec4 position_range, vec4 color_type) {}

#include "light_tree.glsl"

// `n` iterations, counted (the sum keeps the loop from being folded away).
uint counted_loop(uint n) {
    uint count = 0u;
    for (uint i = 0u; i < n; ++i) count += 1u + (i & 0u);
    return count;
}

void main() {
    if (gl_GlobalInvocationID.x == 0u) {
        results[0] = uvec4(counted_loop(LLVMPIPE_LOOP_LIMIT + 1000u), 0u, 0u, 0u);
        return;
    }
    uint before = counted_loop(2u * CUT_CAPACITY);
    // A point of a floor at the origin, seen from above, as the lighting pass would see it.
    Surface s = Surface(vec3(0.0), vec3(0.0, 1.0, 0.0), vec3(0.5), vec3(0.25), 16.0);
    vec3 v = vec3(0.0, 1.0, 0.0);
    uint visits = 0u;
    vec3 estimate, bound;
    uint taken = walk_cut(pixel_surface(s, v), s, v, vec3(0.0), 0.0, false, 0u, OWN_CUT_VISITS, visits,
                          OWN_CUT_VISITS, estimate, bound);
    uint after = counted_loop(LIGHTS_PER_DISPATCH);
    results[1] = uvec4(before, taken, visits, after);
}
