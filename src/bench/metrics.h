// Image error metrics of the benchmark: a rendered frame against a ground truth.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace bench {

struct ImageError {
    double peak = 0;     // max RGB value of the truth
    double rmse = 0;     // RMS of the RGB differences, relative to the peak
    double max_abs = 0;  // max RGB difference, relative to the peak
    double psnr_db = 0;  // of the tone-mapped images (exposure, clamp, sRGB), peak 1; inf if equal
    int non_finite = 0;  // NaN/Inf channels in the frame (not counted in the other metrics)
};

// `rgba`: the frame, interleaved float RGBA; `truth`: one RGBA value per pixel.
ImageError compare_images(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, double exposure);

// |frame - truth| / peak per pixel (max over RGB) as an 8-bit RGB heat map, log-scaled from
// 1e-6 (black) to 1 (white) through blue, red and yellow; NaN/Inf shows magenta.
std::vector<std::uint8_t> error_heat_map(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, double peak);

// Steps at the borders of a tiled method's tiles, beyond the truth's own: over every pair of
// neighbouring pixels across a border of `tile` x `tile` tiles, both covered in the truth (alpha >
// 0), the step of the tone-mapped frame (exposure, clamp, sRGB, 0..1) minus the truth's step there,
// per channel. A cut that changes from tile to tile shows as a seam.
struct TileSeams {
    int pairs = 0;              // pixel pairs across tile borders
    int above = 0;              // of them, those with an excess above 1/255 in some channel
    double max_excess_255 = 0;  // the largest excess, in 1/255
};
TileSeams tile_seams(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, int width, int height, int tile,
                     double exposure);

// Flicker from one frame of a camera path to the next: where the truth is stable (its tone-mapped
// value changes by at most 1/255 in every channel, the pixel covered in both), the change of the
// tone-mapped frame beyond the truth's own change.
struct Flicker {
    int stable = 0;             // covered pixels where the truth changes by at most 1/255
    int flickering = 0;         // of them, those whose frame changes by more than 1/255 beyond it
    double max_excess_255 = 0;  // the largest such change, in 1/255
};
Flicker flicker(std::span<const float> previous, const std::vector<glm::dvec4>& previous_truth, std::span<const float> rgba,
                const std::vector<glm::dvec4>& truth, double exposure);

// The exposure of a truth's PNG and of the frames compared with it: the 99th percentile of its
// brightest channel over covered pixels maps to 0.8. With thousands of lights a fixed exposure
// saturates the image, and every method then "matches" it.
double truth_exposure(const std::vector<glm::dvec4>& truth);

// Tone-mapped 8-bit RGB of linear values, as color.png does (io::write_png_preview).
std::vector<std::uint8_t> tone_mapped(const std::vector<glm::dvec4>& linear, double exposure);

}  // namespace bench
