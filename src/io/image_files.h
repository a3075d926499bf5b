// Image outputs of `shadelab render`: float EXR (color.exr, aov.exr) and the sRGB PNG preview.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/io_error.h"

namespace io {

// One planar float channel of width*height values, row-major, top row first.
struct ExrChannel {
    std::string name;
    std::vector<float> values;
};

// Writes a scanline OpenEXR file with FLOAT channels, ZIP compression. Throws IoError naming the path.
// Channel names must be non-empty and unique. The file is written under a temporary name and
// renamed into place, so a failed write never leaves a partial file at `path`.
void write_exr(const std::string& path, int width, int height, const std::vector<ExrChannel>& channels);

// Reads every channel of an EXR file as float (for tests and the benchmark). Throws IoError.
// Channels come back in the file's order (OpenEXR sorts them by name); HALF and UINT are converted.
struct ExrImage {
    int width = 0, height = 0;
    std::vector<ExrChannel> channels;
    // nullptr when there is no channel of that name.
    const ExrChannel* find(std::string_view name) const;
};
ExrImage read_exr(const std::string& path);

// Tone-mapped preview: value*exposure, clamp to [0,1], sRGB encode (exact piecewise sRGB OETF), 8-bit RGB PNG.
// `rgba` is interleaved RGBA float, width*height*4; alpha is ignored (the PNG is opaque).
// NaN or Inf inputs are written as magenta (255,0,255) so they are visible, never silently black.
// `exposure` must be finite and > 0. Written under a temporary name and renamed, like write_exr.
void write_png_preview(const std::string& path, int width, int height, std::span<const float> rgba, double exposure);

// An 8-bit RGB PNG of `rgb` (width*height*3 bytes, top row first), written all or nothing.
void write_png_rgb8(const std::string& path, int width, int height, std::span<const std::uint8_t> rgb);

// The sRGB encode used above, exposed for tests: linear [0,1] -> encoded [0,1].
// Inputs outside [0,1] are clamped; NaN stays NaN.
double srgb_encode(double linear);

// Auto exposure: the multiplier that takes the geometric mean of the luminance (Rec. 709) over the
// covered pixels (A != 0; finite values only) to 0.18, the photographer's mid grey; 1 for an
// image with no lit surface. Within [1e-6, 1e6], the range --exposure accepts.
double auto_exposure(std::span<const float> rgba);
// The same from the mean of log(max(luminance, 1e-6)) over `count` pixels (the viewer sums on the GPU).
double auto_exposure_from_log_mean(double mean_log_luminance, std::size_t count);

}  // namespace io
