#version 460
#extension GL_GOOGLE_include_directive : require
// Forward pass, fragment stage: flat and Gouraud take the vertex stage's radiance; Phong shading
// evaluates the model here with the interpolated position and (renormalised) normal. Fog is per
// fragment for all three.
#include "shared.h"
#include "phong.glsl"

layout(constant_id = SPEC_FORWARD_MODE) const uint spec_forward_mode = FORWARD_PHONG;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1) uniform samplerBuffer lights;
layout(set = 0, binding = 2) uniform sampler2D albedo_texture;
layout(push_constant) uniform DrawBlock { ForwardDraw draw; };

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) flat in vec3 in_flat_radiance;
layout(location = 3) in vec3 in_smooth_radiance;
layout(location = 4) in vec2 in_uv;

layout(location = 0) out vec4 out_color;  // rgb radiance after fog, a = coverage

void main() {
    Surface s;
    s.position = in_position;
    s.normal = usable_normal(in_normal);
    s.albedo = draw.material.albedo.rgb;
    if (spec_albedo_texture) s.albedo *= texture(albedo_texture, in_uv).rgb;
    s.specular = draw.material.specular_shininess.rgb;
    s.shininess = draw.material.specular_shininess.w;
    float d;
    vec3 v = view_direction(s, frame, d);
    vec3 radiance;
    if (spec_forward_mode == FORWARD_FLAT) {
        radiance = in_flat_radiance;
    } else if (spec_forward_mode == FORWARD_GOURAUD) {
        radiance = in_smooth_radiance;
    } else {
        radiance = draw.lights.range.z != 0u ? shade_ambient(s, frame) : vec3(0.0);
        uint reached = 0u;
        uint end = min(light_count(frame), draw.lights.range.y);
        for (uint i = draw.lights.range.x; i < end; ++i)
            radiance += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, reached);
    }
    // The first light range writes the colour with fog; later ones add their lights' share,
    // weighted as fog weighs the surface (the pipeline blends them in additively).
    out_color = draw.lights.range.z != 0u ? vec4(apply_fog(radiance, d, frame), 1.0)
                                          : vec4(fog_factor(d, frame) * radiance, 0.0);
}
