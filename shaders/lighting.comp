#version 460
#extension GL_GOOGLE_include_directive : require
// Lighting pass, all lights per pixel: reads the G-buffer, evaluates the model for every light.
#include "shared.h"
#include "phong.glsl"

layout(local_size_x = LIGHTING_GROUP_SIZE, local_size_y = LIGHTING_GROUP_SIZE) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, rgba32f) uniform readonly image2D g_position;
layout(set = 0, binding = 2, rgba32f) uniform readonly image2D g_normal;
layout(set = 0, binding = 3, rgba8) uniform readonly image2D g_albedo;
layout(set = 0, binding = 4, rgba8) uniform readonly image2D g_specular;
layout(set = 0, binding = 5) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 6, rgba32f) uniform writeonly image2D out_color;

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(frame.extent.x) || pixel.y >= int(frame.extent.y)) return;

    vec4 position = imageLoad(g_position, pixel);
    if (position.w == 0.0) {
        vec3 empty = frame.modes.z != 0u ? frame.fog_color.rgb : frame.background.rgb;
        imageStore(out_color, pixel, vec4(empty, 0.0));
        return;
    }
    vec4 normal_m = imageLoad(g_normal, pixel);
    Surface s;
    s.position = position.xyz;
    s.normal = usable_normal(normal_m.xyz);
    s.albedo = imageLoad(g_albedo, pixel).rgb;
    s.specular = imageLoad(g_specular, pixel).rgb;
    s.shininess = normal_m.w;

    float d;
    vec3 v = view_direction(s, frame, d);
    vec3 radiance = shade_ambient(s, frame);
    for (uint i = 0u; i < frame.modes.w; ++i)
        radiance += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame);
    imageStore(out_color, pixel, vec4(apply_fog(radiance, d, frame), 1.0));
}
