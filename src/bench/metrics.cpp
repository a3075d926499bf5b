#include "bench/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/image_files.h"

namespace bench {
namespace {

std::uint8_t to_byte(double unit) { return std::uint8_t(std::lround(std::clamp(unit, 0.0, 1.0) * 255.0)); }

// The tone map of color.png, before its rounding to 8 bits (a NaN maps to 1, as far from any
// finite value as the map reaches).
double display(double linear, double exposure) {
    return std::isfinite(linear) ? io::srgb_encode(std::max(linear, 0.0) * exposure) : 1.0;
}

}  // namespace

ImageError compare_images(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, double exposure) {
    ImageError e;
    for (const glm::dvec4& t : truth) e.peak = std::max({e.peak, t.r, t.g, t.b});
    double sum_sq = 0, sum_sq_mapped = 0;
    size_t counted = 0;
    for (size_t i = 0; i < truth.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const double v = rgba[4 * i + c];
            if (!std::isfinite(v)) {
                ++e.non_finite;
                continue;
            }
            const double d = v - truth[i][c];
            sum_sq += d * d;
            e.max_abs = std::max(e.max_abs, std::abs(d));
            const double m = io::srgb_encode(v * exposure) - io::srgb_encode(truth[i][c] * exposure);
            sum_sq_mapped += m * m;
            ++counted;
        }
    }
    const double scale = e.peak > 0 ? 1.0 / e.peak : 1.0;
    e.rmse = counted ? std::sqrt(sum_sq / double(counted)) * scale : 0.0;
    e.max_abs *= scale;
    const double mse_mapped = counted ? sum_sq_mapped / double(counted) : 0.0;
    e.psnr_db = mse_mapped > 0 ? 10.0 * std::log10(1.0 / mse_mapped) : std::numeric_limits<double>::infinity();
    return e;
}

std::vector<std::uint8_t> error_heat_map(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, double peak) {
    std::vector<std::uint8_t> out(truth.size() * 3);
    const double scale = peak > 0 ? 1.0 / peak : 1.0;
    for (size_t i = 0; i < truth.size(); ++i) {
        double err = 0;
        bool finite = true;
        for (int c = 0; c < 3; ++c) {
            const double v = rgba[4 * i + c];
            finite &= std::isfinite(v);
            if (finite) err = std::max(err, std::abs(v - truth[i][c]) * scale);
        }
        std::uint8_t* px = &out[3 * i];
        if (!finite) {
            px[0] = 255, px[1] = 0, px[2] = 255;
            continue;
        }
        // Six decades, 1e-6 .. 1, onto a black-blue-red-yellow-white ramp.
        const double x = std::clamp((std::log10(std::max(err, 1e-12)) + 6.0) / 6.0, 0.0, 1.0);
        px[0] = to_byte(1.6 * x - 0.3);
        px[1] = to_byte(2.0 * x - 1.0);
        px[2] = to_byte(x < 0.35 ? 3.0 * x : (x > 0.75 ? 4.0 * (x - 0.75) : 1.05 - 3.0 * (x - 0.35)));
    }
    return out;
}

TileSeams tile_seams(std::span<const float> rgba, const std::vector<glm::dvec4>& truth, int width, int height, int tile,
                     double exposure) {
    TileSeams seams;
    const auto pair = [&](size_t i, size_t j) {
        if (truth[i].a <= 0 || truth[j].a <= 0) return;
        ++seams.pairs;
        double excess = 0;
        for (int c = 0; c < 3; ++c) {
            const double step = display(rgba[4 * i + c], exposure) - display(rgba[4 * j + c], exposure);
            const double own = display(truth[i][c], exposure) - display(truth[j][c], exposure);
            excess = std::max(excess, std::abs(step - own) * 255.0);
        }
        seams.above += excess > 1.0 ? 1 : 0;
        seams.max_excess_255 = std::max(seams.max_excess_255, excess);
    };
    for (int y = 0; y < height; ++y)
        for (int x = tile; x < width; x += tile) pair(size_t(y) * width + x - 1, size_t(y) * width + x);
    for (int y = tile; y < height; y += tile)
        for (int x = 0; x < width; ++x) pair(size_t(y - 1) * width + x, size_t(y) * width + x);
    return seams;
}

Flicker flicker(std::span<const float> previous, const std::vector<glm::dvec4>& previous_truth, std::span<const float> rgba,
                const std::vector<glm::dvec4>& truth, double exposure) {
    Flicker f;
    for (size_t i = 0; i < truth.size(); ++i) {
        if (truth[i].a <= 0 || previous_truth[i].a <= 0) continue;
        double own = 0, excess = 0;
        for (int c = 0; c < 3; ++c) {
            const double truth_change = display(truth[i][c], exposure) - display(previous_truth[i][c], exposure);
            const double change = display(rgba[4 * i + c], exposure) - display(previous[4 * i + c], exposure);
            own = std::max(own, std::abs(truth_change) * 255.0);
            excess = std::max(excess, std::abs(change - truth_change) * 255.0);
        }
        if (own > 1.0) continue;
        ++f.stable;
        f.flickering += excess > 1.0 ? 1 : 0;
        f.max_excess_255 = std::max(f.max_excess_255, excess);
    }
    return f;
}

double truth_exposure(const std::vector<glm::dvec4>& truth) {
    std::vector<double> peaks;
    for (const glm::dvec4& t : truth)
        if (t.a > 0.0) peaks.push_back(std::max({t.r, t.g, t.b}));
    if (peaks.empty()) return 1.0;
    const size_t k = std::min(peaks.size() - 1, size_t(0.99 * double(peaks.size())));
    std::nth_element(peaks.begin(), peaks.begin() + k, peaks.end());
    return peaks[k] > 0.0 ? 0.8 / peaks[k] : 1.0;
}

std::vector<std::uint8_t> tone_mapped(const std::vector<glm::dvec4>& linear, double exposure) {
    std::vector<std::uint8_t> out(linear.size() * 3);
    for (size_t i = 0; i < linear.size(); ++i)
        for (int c = 0; c < 3; ++c) out[3 * i + c] = to_byte(io::srgb_encode(linear[i][c] * exposure));
    return out;
}

}  // namespace bench
