#version 460
#extension GL_GOOGLE_include_directive : require
// G-buffer pass: what the lighting pass reads, per pixel. Layout in render/gbuffer_pass.h.
#include "shared.h"
#include "phong.glsl"

layout(set = 0, binding = 1) uniform sampler2D albedo_texture;  // linear rho; 1x1 white without one
layout(push_constant) uniform MaterialBlock { GpuMaterial material; };

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

layout(location = 0) out vec4 out_position;  // xyz camera-relative position, w = 1 (coverage)
layout(location = 1) out vec4 out_normal;    // xyz unit normal (interpolated, renormalised), w = m
layout(location = 2) out vec4 out_albedo;    // rgb = rho
layout(location = 3) out vec4 out_specular;  // rgb = rho_s

void main() {
    vec3 albedo = material.albedo.rgb;
    if (spec_albedo_texture) albedo *= texture(albedo_texture, in_uv).rgb;
    out_position = vec4(in_position, 1.0);
    out_normal = vec4(usable_normal(in_normal), material.specular_shininess.w);
    out_albedo = vec4(albedo, 1.0);
    out_specular = vec4(material.specular_shininess.rgb, 1.0);
}
