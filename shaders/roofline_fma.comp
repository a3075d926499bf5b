#version 460
#extension GL_GOOGLE_include_directive : require
// Plain multiply-add ceiling: FMA_CHAINS independent chains of FMA_STEPS steps per invocation.
#include "shared.h"

#define FMA_CHAINS 8
#define FMA_STEPS 32

layout(local_size_x = TILE_SIZE, local_size_y = TILE_SIZE) in;
layout(set = 0, binding = 0) uniform FrameBlock { FrameParams frame; };
layout(set = 0, binding = 1, std430) writeonly buffer Sink { vec4 sink[]; };

void main() {
    uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= frame.extent.x || id.y >= frame.extent.y) return;
    float a = frame.weights.x, b = frame.weights.y;  // run-time values: nothing folds
    float x[FMA_CHAINS];
    for (int c = 0; c < FMA_CHAINS; ++c) x[c] = float(id.x + c) * 1e-3;
    for (uint k = 0u; k < light_count(frame); ++k)
        for (int step = 0; step < FMA_STEPS; ++step)
            for (int c = 0; c < FMA_CHAINS; ++c) x[c] = fma(x[c], a, b);
    float sum = 0.0;
    for (int c = 0; c < FMA_CHAINS; ++c) sum += x[c];
    sink[id.y * frame.extent.x + id.x] = vec4(sum);
}
