#version 460
#extension GL_GOOGLE_include_directive : require
// Forward pass, vertex stage. Flat and Gouraud evaluate the model here, per vertex (before fog,
// which is applied per fragment); Phong shading only passes position and normal on.
#include "shared.h"
#include "phong.glsl"

layout(constant_id = SPEC_FORWARD_MODE) const uint spec_forward_mode = FORWARD_PHONG;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 2) uniform sampler2D albedo_texture;  // linear rho; 1x1 white without one
layout(push_constant) uniform DrawBlock { ForwardDraw draw; };

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;

layout(location = 0) out vec3 out_position;
layout(location = 1) out vec3 out_normal;
layout(location = 2) flat out vec3 out_flat_radiance;  // Vulkan's provoking vertex is the first
layout(location = 3) out vec3 out_smooth_radiance;
layout(location = 4) out vec2 out_uv;
// A pass split over light ranges draws each triangle once per range, the later ones where the
// depth equals the first's: the position must come out bit for bit the same each time.
invariant gl_Position;

void main() {
    out_position = in_position;
    out_normal = in_normal;
    out_uv = in_uv;
    vec3 radiance = vec3(0.0);
    if (spec_forward_mode != FORWARD_PHONG) {
        Surface s;
        s.position = in_position;
        s.normal = usable_normal(in_normal);
        s.albedo = draw.material.albedo.rgb;
        if (spec_albedo_texture) s.albedo *= textureLod(albedo_texture, in_uv, 0.0).rgb;  // at the vertex
        s.specular = draw.material.specular_shininess.rgb;
        s.shininess = draw.material.specular_shininess.w;
        float d;
        vec3 v = view_direction(s, frame, d);
        if (draw.lights.range.z != 0u) radiance = shade_ambient(s, frame);
        uint reached = 0u;  // statistics are the deferred passes' concern
        uint end = min(light_count(frame), draw.lights.range.y);
        for (uint i = draw.lights.range.x; i < end; ++i)
            radiance += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, reached);
    }
    out_flat_radiance = radiance;
    out_smooth_radiance = radiance;
    gl_Position = frame.view_proj * vec4(in_position, 1.0);
}
