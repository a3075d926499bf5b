#version 460
#extension GL_GOOGLE_include_directive : require
// Light tree, step 1 of 2: what the cut needs of each tile's surface (TileSurface): boxes around
// its points, unit normals, mirrored view directions and reflectances, and a lower bound of the
// radiance its brightest pixel receives, bounded from below at every other pixel of every other
// row by the nodes of one level of the tree (CUT_BOUND_LEVEL) and the ambient term. One
// invocation per tile walks its pixels once.
#include "shared.h"
#include "phong.glsl"

#include "gbuffer_surface.glsl"  // bindings 1-4

layout(local_size_x = CULL_GROUP, local_size_y = CULL_GROUP) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 5, std430) writeonly buffer Surfaces { TileSurface tile_surface[]; };
layout(set = 0, binding = 6) uniform samplerBuffer nodes;  // GpuTreeNode, then GpuNodeSpread (shared.h)
layout(push_constant) uniform CutBlock { TreeCut cut; };

#include "light_tree.glsl"

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= tiles.x || id.y >= tiles.y) return;
    ivec2 first = ivec2(id) * TILE_SIZE;
    ivec2 end = min(first + TILE_SIZE, ivec2(frame.extent.xy));

    const vec4 empty_lo = vec4(3.0e38), empty_hi = vec4(-3.0e38);
    TileSurface t;
    t.radiance = vec4(0.0);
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
            TileSurface p = pixel_surface(s, view_direction(s, frame, d));
            vec2 off_middle = vec2(pixel) - middle;
            float off_middle2 = dot(off_middle, off_middle);
            if (off_middle2 < nearest) {
                nearest = off_middle2;
                t.middle_position = vec4(s.position, 1.0);
                t.middle_normal = vec4(s.normal, s.shininess);
                t.middle_albedo = vec4(s.albedo, 0.0);
                t.middle_specular = vec4(s.specular, 0.0);
            }
            t.lo = min(t.lo, p.lo);
            t.hi = max(t.hi, p.hi);
            t.albedo_lo = min(t.albedo_lo, p.albedo_lo);
            t.albedo_hi = max(t.albedo_hi, p.albedo_hi);
            t.specular_lo = min(t.specular_lo, p.specular_lo);
            t.specular_hi = max(t.specular_hi, p.specular_hi);
            // A zero normal receives no direct light at all, from the cut or from every light: it
            // constrains no bound.
            if (s.normal == vec3(0.0)) continue;
            t.normal_lo = min(t.normal_lo, p.normal_lo);
            t.normal_hi = max(t.normal_hi, p.normal_hi);
            t.mirror_lo = min(t.mirror_lo, p.mirror_lo);
            t.mirror_hi = max(t.mirror_hi, p.mirror_hi);
            // The brightest pixel's bound from a quarter of the pixels (even x and y): neighbours'
            // bounds differ little, and a quarter of them cost a quarter (the mean cut grew 2%,
            // the cut pass took 15 ms less of 210; many_lights, 4096 lights, 1280x720, E = 0.5).
            if (((x | y) & 1) == 0)
                t.radiance.rgb = max(t.radiance.rgb, radiance_lower_bound(p, CUT_BOUND_LEVEL, frame));
        }
    tile_surface[id.y * tiles.x + id.x] = t;
}
