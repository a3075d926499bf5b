// The exact image on sampled pixels: the CPU double-precision model with every light at full
// reach, at K pixels spread over the image, against what a frame's lighting made of them. For
// light counts whose exact image would take too long to shade everywhere (10^5 lights and more).
#pragma once

#include <cstdint>

#include "render/renderer.h"
#include "scene/scene.h"

namespace render {

struct SampledCheck {
    int requested = 0;  // pixels asked for (at most the image's)
    int compared = 0;   // of those, the covered ones
    // |frame - exact| / exact per channel (exact > 0), the largest channel per pixel: the largest
    // and the mean over the compared pixels.
    double max_relative = 0, mean_relative = 0;
    // deferred-tree: the largest proven bound (error_bound) at the compared pixels, and the pixels
    // whose error passes it, beyond the float lighting's own rounding (rounding_allowance).
    double max_bound = 0;
    int over_bound = 0;
    double rounding_allowance = 0;  // relative to the sampled pixels' peak
    double ms = 0;                  // the model's wall time
};

// The k pixels: a lattice over the image, cols x rows with cols / rows near its aspect, the first
// k in row order (k at most width x height); pixel indices y * width + x.
std::vector<size_t> sample_pixels(int width, int height, int k);

// `frame` (a deferred method's: it holds the G-buffer the lighting read) at sample_pixels(k),
// against the model on `exact_scene`, the scene with every light at full reach (no cutoff).
SampledCheck check_sampled_pixels(const Frame& frame, const scene::Scene& exact_scene, int k);

}  // namespace render
