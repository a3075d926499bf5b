#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_arithmetic : require
// Lighting pass: reads the G-buffer and evaluates the model (phong.glsl) per pixel, over every
// light (deferred-naive) or over the tile's list from the culling pass (deferred, SPEC_TILED).
#include "shared.h"
#include "phong.glsl"

// rgba32f or rgba16f: the G-buffer precision this variant reads (CMakeLists.txt compiles both).
#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

layout(local_size_x = TILE_SIZE, local_size_y = TILE_SIZE) in;
layout(constant_id = SPEC_TILED) const bool spec_tiled = false;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 2, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_normal;
layout(set = 0, binding = 3, rgba16) uniform readonly image2D g_albedo;
layout(set = 0, binding = 4, rgba16) uniform readonly image2D g_specular;
layout(set = 0, binding = 5) uniform samplerBuffer lights;  // GpuLight, two texels each
layout(set = 0, binding = 6, rgba32f) uniform writeonly image2D out_color;
layout(set = 0, binding = 7, std430) readonly buffer Lists { TileList tile_list[]; };
// The lights of every tile's list, copied by the culling pass: read in order, without an index
// (through a texel buffer: lavapipe reads those faster than storage buffers, which it scalarises).
layout(set = 0, binding = 8) uniform samplerBuffer pool;
layout(set = 0, binding = 9, std430) buffer Stats { TileStats tile_stats[]; };  // zeroed before the pass
layout(set = 0, binding = 10) uniform usamplerBuffer coarse_light;  // where the pool was full

vec3 shade_pixel(vec4 position, ivec2 pixel, uint tile, inout uint evaluated, inout uint reached) {
    if (position.w == 0.0) return frame.modes.z != 0u ? frame.fog_color.rgb : frame.background.rgb;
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
    uvec4 list = spec_tiled ? tile_list[tile].list : uvec4(0u, frame.modes.w, TILE_LIST_ALL, 0u);
    if (list.z == TILE_LIST_POOL) {
        for (uint k = 0u; k < list.y; ++k) {
            int entry = int(2u * (list.x + k));
            radiance += shade_light(s, v, texelFetch(pool, entry), texelFetch(pool, entry + 1), frame, reached);
        }
        evaluated += list.y;
    } else if (list.z == TILE_LIST_COARSE) {
        for (uint k = 0u; k < list.y; ++k) {
            int i = int(texelFetch(coarse_light, int(list.x + k)).x);
            radiance += shade_light(s, v, texelFetch(lights, 2 * i), texelFetch(lights, 2 * i + 1), frame, reached);
        }
        evaluated += list.y;
    } else {  // all lights: the naive method, or a tile whose lists overflowed (exact either way)
        for (uint i = 0u; i < frame.modes.w; ++i)
            radiance += shade_light(s, v, texelFetch(lights, int(2u * i)), texelFetch(lights, int(2u * i + 1u)), frame, reached);
        evaluated += frame.modes.w;
    }
    return apply_fog(radiance, d, frame);
}

void main() {
    uint tile = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    uint evaluated = 0u, reached = 0u;
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x < int(frame.extent.x) && pixel.y < int(frame.extent.y)) {
        vec4 position = imageLoad(g_position, pixel);
        imageStore(out_color, pixel, vec4(shade_pixel(position, pixel, tile, evaluated, reached), position.w));
    }
    // Counts per tile: summed in the subgroup, then one atomic per subgroup (no barrier, which
    // lavapipe would pay for at every invocation).
    uint e = subgroupAdd(evaluated), r = subgroupAdd(reached);
    if (subgroupElect()) {
        atomicAdd(tile_stats[tile].counts.x, e);
        atomicAdd(tile_stats[tile].counts.y, r);
    }
}
