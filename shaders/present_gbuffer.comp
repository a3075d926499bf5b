#version 460
#extension GL_GOOGLE_include_directive : require
// The viewer's G-buffer views: each channel the lighting pass reads, as a picture.
#include "shared.h"

#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

layout(local_size_x = 8, local_size_y = 8) in;

layout(set = 0, binding = 0, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_normal;
layout(set = 0, binding = 2, rgba16) uniform readonly image2D g_albedo;
layout(set = 0, binding = 3, rgba16) uniform readonly image2D g_specular;
layout(set = 0, binding = 4, rgba8) uniform writeonly image2D display;
layout(push_constant) uniform PresentBlock {
    uvec4 mode;    // x = VIEW_*
    vec4 params;   // z = position scale (1 / the scene's size), w = the largest shininess
};

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(display);
    if (pixel.x >= size.x || pixel.y >= size.y) return;
    vec4 p = imageLoad(g_position, pixel);
    vec4 n = imageLoad(g_normal, pixel);
    vec3 color = vec3(0.0);
    if (p.w != 0.0) {
        if (mode.x == VIEW_POSITION) color = fract(p.xyz * params.z * 4.0);  // bands: camera-relative position
        else if (mode.x == VIEW_NORMAL) color = n.xyz * 0.5 + 0.5;
        else if (mode.x == VIEW_ALBEDO) color = imageLoad(g_albedo, pixel).rgb;
        else if (mode.x == VIEW_SPECULAR) color = imageLoad(g_specular, pixel).rgb;
        else color = vec3(n.w / max(params.w, 1e-30));  // VIEW_SHININESS
    }
    imageStore(display, pixel, vec4(color, 1.0));
}
