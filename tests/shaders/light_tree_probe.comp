#version 460
#extension GL_GOOGLE_include_directive : require
// For tests/test_light_tree_bounds.cpp: radiance_bounds of shaders/light_tree.glsl, the bounds of
// what one light anywhere in a box gives a surface, and specular_derivative_bounds, those of the
// specular kernel's gradient and Hessian over it, evaluated for given cases (one invocation a
// case), so that a test compares them with the model's extremes over the box and the surface.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = 1) in;

struct ProbeCase {
    TileSurface surface;
    vec4 lo, hi;  // xyz: the box of light positions
};

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1) uniform samplerBuffer nodes;  // light_tree.glsl's; not read here
layout(set = 0, binding = 2, std430) readonly buffer Cases { ProbeCase cases[]; };
layout(set = 0, binding = 3, std430) writeonly buffer Results { vec4 results[]; };
layout(push_constant) uniform CutBlock { TreeCut cut; };

void cut_entry(uint i, vec4 position_range, vec4 color_type) {}

#include "light_tree.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    NodeBounds b = radiance_bounds(cases[i].surface, cases[i].lo.xyz, cases[i].hi.xyz, frame);
    // As cluster_error takes them: only where the box lies in front of every normal.
    vec2 derivatives = b.cosine_dots.x > 0.0 && b.d_min > float(MIN_LIGHT_DISTANCE)
                           ? specular_derivative_bounds(cases[i].surface, b, frame)
                           : vec2(-1.0);
    results[5u * i] = vec4(b.least, b.d_min);
    results[5u * i + 1u] = vec4(b.most, 0.0);
    results[5u * i + 2u] = vec4(b.specular_least, 0.0);
    results[5u * i + 3u] = vec4(b.specular_most, 0.0);
    results[5u * i + 4u] = vec4(derivatives, 0.0, 0.0);
}
