#version 460
#extension GL_GOOGLE_include_directive : require
// Light tree, step 1 of 2: what the cut needs of each tile's surface (TileSurface): boxes around
// its points, unit normals, mirrored view directions and reflectances, and its covered pixel
// nearest the middle. One invocation per tile walks its pixels once.
#include "shared.h"
#include "phong.glsl"

#include "gbuffer_surface.glsl"  // bindings 1-4

layout(local_size_x = CULL_GROUP, local_size_y = CULL_GROUP) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 5, std430) writeonly buffer Surfaces { TileSurface tile_surface[]; };

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= tiles.x || id.y >= tiles.y) return;
    ivec2 first = ivec2(id) * TILE_SIZE;
    ivec2 end = min(first + TILE_SIZE, ivec2(frame.extent.xy));

    const vec4 empty_lo = vec4(3.0e38), empty_hi = vec4(-3.0e38);
    TileSurface t;
    t.lo = empty_lo; t.hi = empty_hi;
    t.normal_lo = empty_lo; t.normal_hi = empty_hi;
    t.mirror_lo = empty_lo; t.mirror_hi = empty_hi;
    t.albedo_lo = empty_lo; t.albedo_hi = empty_hi;
    t.specular_lo = empty_lo; t.specular_hi = empty_hi;
    t.middle_position = t.middle_normal = t.middle_albedo = t.middle_specular = vec4(0.0);
    vec2 middle = vec2(first + end - 1) * 0.5;
    float nearest = 3.0e38;
    for (int y = first.y; y < end.y; ++y)
        for (int x = first.x; x < end.x; ++x) {
            ivec2 pixel = ivec2(x, y);
            vec4 position = imageLoad(g_position, pixel);
            if (position.w == 0.0) continue;
            Surface s = gbuffer_surface(position, pixel);  // as the lighting pass reads it
            float d;
            vec3 v = view_direction(s, frame, d);
            // Each box grows by the pixel's own values (as light_tree.glsl's pixel_surface).
            vec4 position_p = vec4(s.position, 0.0), albedo_p = vec4(s.albedo, s.shininess);
            vec4 specular_p = vec4(s.specular, 0.0), normal_p = vec4(s.normal, 0.0);
            vec4 mirror_p = vec4(2.0 * dot(s.normal, v) * s.normal - v, 0.0);
            vec2 off_middle = vec2(pixel) - middle;
            float off_middle2 = dot(off_middle, off_middle);
            if (off_middle2 < nearest) {
                nearest = off_middle2;
                t.middle_position = vec4(s.position, 1.0);
                t.middle_normal = vec4(s.normal, s.shininess);
                t.middle_albedo = vec4(s.albedo, 0.0);
                t.middle_specular = vec4(s.specular, 0.0);
            }
            t.lo = min(t.lo, position_p);
            t.hi = max(t.hi, position_p);
            t.albedo_lo = min(t.albedo_lo, albedo_p);
            t.albedo_hi = max(t.albedo_hi, albedo_p);
            t.specular_lo = min(t.specular_lo, specular_p);
            t.specular_hi = max(t.specular_hi, specular_p);
            // A zero normal receives no direct light at all, from the cut or from every light: it
            // constrains no bound.
            if (s.normal == vec3(0.0)) continue;
            t.normal_lo = min(t.normal_lo, normal_p);
            t.normal_hi = max(t.normal_hi, normal_p);
            t.mirror_lo = min(t.mirror_lo, mirror_p);
            t.mirror_hi = max(t.mirror_hi, mirror_p);
        }
    tile_surface[id.y * tiles.x + id.x] = t;
}
