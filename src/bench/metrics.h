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

// Tone-mapped 8-bit RGB of linear values, as color.png does (io::write_png_preview).
std::vector<std::uint8_t> tone_mapped(const std::vector<glm::dvec4>& linear, double exposure);

}  // namespace bench
