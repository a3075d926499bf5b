#version 460
#extension GL_GOOGLE_include_directive : require
// Arithmetic ceiling of the lighting pass: the same phong.glsl evaluation, with every light made
// in registers from its index (no memory reads in the loop). One invocation is one pixel.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = TILE_SIZE, local_size_y = TILE_SIZE) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, std430) writeonly buffer Sink { vec4 sink[]; };  // keeps the work alive

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= frame.extent.x || id.y >= frame.extent.y) return;
    vec2 uv = vec2(id) / vec2(frame.extent.xy);
    Surface s;
    s.position = vec3(uv.x * 8.0 - 4.0, 0.0, uv.y * 8.0 - 4.0);
    s.normal = vec3(0.0, 1.0, 0.0);
    s.albedo = vec3(0.6);
    s.specular = vec3(1.0);
    s.shininess = 32.0;
    float d;
    vec3 v = view_direction(s, frame, d);
    vec3 radiance = vec3(0.0);
    uint reached = 0u;
    for (uint i = 0u; i < light_count(frame); ++i) {
        // A light near the pixel, different for every index: arithmetic only. Its range (4) holds
        // the pixel, so the evaluation is the one a listed light in range gets, window included.
        float fi = float(i);
        vec4 position_range = vec4(s.position + vec3(fract(fi * 0.618) - 0.5, 0.5 + fract(fi * 0.414), fract(fi * 0.732) - 0.5), 4.0);
        vec4 color_type = vec4(vec3(0.5), float(LIGHT_POINT));
        radiance += shade_light(s, v, position_range, color_type, frame, reached);
    }
    sink[id.y * frame.extent.x + id.x] = vec4(radiance, float(reached));
}
