// Compute microbenchmarks that bound the lighting pass from above on the same device: the model
// evaluated with every light made in registers (the arithmetic ceiling) and a plain FMA loop.
#pragma once

#include "scene/scene.h"

namespace gpu {
struct Context;
}

namespace bench {

struct Roofline {
    int width = 0, height = 0, lights = 0, frames = 0;
    double phong_ms = 0;  // median of one dispatch over width x height pixels x lights
    double phong_evaluations_per_s = 0;
    double fma_ms = 0;
    double fma_per_s = 0;  // multiply-adds per second
};

// `scene` chooses the specialisation (the model's features) so the ceiling matches what the
// lighting pass compiles for it.
Roofline measure_roofline(const gpu::Context& ctx, const scene::Scene& scene, int width, int height, int lights,
                          int frames);

}  // namespace bench
