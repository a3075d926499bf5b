#version 460
#extension GL_GOOGLE_include_directive : require
// Culling, step 1 of 3: the boxes of each tile's surface points, one per depth slice.
// One invocation per tile walks its pixels twice (distance range, then boxes): no barrier and no
// shared-memory atomic, which lavapipe pays for at every invocation.
#include "shared.h"

// rgba32f or rgba16f: the G-buffer precision this variant reads (CMakeLists.txt compiles both).
#ifndef GBUFFER_GEOMETRY_FORMAT
#error GBUFFER_GEOMETRY_FORMAT must be defined
#endif

layout(local_size_x = CULL_GROUP, local_size_y = CULL_GROUP) in;

layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, GBUFFER_GEOMETRY_FORMAT) uniform readonly image2D g_position;
layout(set = 0, binding = 2, std430) writeonly buffer Bounds { TileBounds tile_bounds[]; };

void main() {
    uvec2 tiles = (frame.extent.xy + (TILE_SIZE - 1)) / TILE_SIZE;
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= tiles.x || id.y >= tiles.y) return;
    ivec2 first = ivec2(id) * TILE_SIZE;
    ivec2 end = min(first + TILE_SIZE, ivec2(frame.extent.xy));

    float near = 3.0e38, far = -3.0e38;
    for (int y = first.y; y < end.y; ++y)
        for (int x = first.x; x < end.x; ++x) {
            vec4 p = imageLoad(g_position, ivec2(x, y));
            if (p.w == 0.0) continue;
            float d = distance(p.xyz, frame.camera_position.xyz);
            near = min(near, d);
            far = max(far, d);
        }

    // Loops over constants only, so that the boxes stay in registers (a run-time index into a
    // local array puts it in memory on lavapipe).
    vec3 lo[CULL_SLICES], hi[CULL_SLICES];
    for (int k = 0; k < CULL_SLICES; ++k) {
        lo[k] = vec3(3.0e38);
        hi[k] = vec3(-3.0e38);
    }
    if (near <= far) {  // some surface in this tile
        float slices_per_unit = float(CULL_SLICES) / max(far - near, 1e-30);
        for (int y = first.y; y < end.y; ++y)
            for (int x = first.x; x < end.x; ++x) {
                vec4 p = imageLoad(g_position, ivec2(x, y));
                if (p.w == 0.0) continue;
                // Clamped as a float first: a huge ratio must not reach the int conversion.
                float d = distance(p.xyz, frame.camera_position.xyz);
                int slice = int(clamp((d - near) * slices_per_unit, 0.0, float(CULL_SLICES - 1)));
                for (int k = 0; k < CULL_SLICES; ++k)
                    if (slice == k) {
                        lo[k] = min(lo[k], p.xyz);
                        hi[k] = max(hi[k], p.xyz);
                    }
            }
    }
    uint tile = id.y * tiles.x + id.x;
    for (int k = 0; k < CULL_SLICES; ++k) {
        tile_bounds[tile].lo[k] = vec4(lo[k], 0.0);
        tile_bounds[tile].hi[k] = vec4(hi[k], 0.0);
    }
}
