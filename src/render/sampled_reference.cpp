#include "render/sampled_reference.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "model/parallel_rows.h"
#include "model/phong.h"
#include "render/reference_shading.h"

namespace render {

std::vector<size_t> sample_pixels(int width, int height, int k) {
    const size_t pixels = size_t(width) * size_t(height);
    const size_t wanted = std::min(pixels, size_t(std::max(k, 0)));
    std::vector<size_t> out;
    if (wanted == 0) return out;
    const int cols = std::clamp(int(std::ceil(std::sqrt(double(wanted) * width / height))), 1, width);
    const int rows = std::clamp(int((wanted + cols - 1) / cols), 1, height);
    for (int j = 0; j < rows && out.size() < wanted; ++j)
        for (int i = 0; i < cols && out.size() < wanted; ++i) {
            const int x = std::min(width - 1, int((i + 0.5) * width / cols));
            const int y = std::min(height - 1, int((j + 0.5) * height / rows));
            out.push_back(size_t(y) * width + x);
        }
    return out;
}

SampledCheck check_sampled_pixels(const Frame& frame, const scene::Scene& exact_scene, int k) {
    const auto start = std::chrono::steady_clock::now();
    const GBufferContents& g = frame.gbuffer;
    const std::vector<size_t> pixels = sample_pixels(g.width, g.height, k);
    std::vector<glm::dvec4> exact(pixels.size(), glm::dvec4(0.0));
    model::for_each_row(int(pixels.size()), [&](int n) {
        const size_t i = pixels[size_t(n)];
        if (g.position[i].w == 0.0f) return;
        exact[size_t(n)] = glm::dvec4(model::shade(gbuffer_surface(g, i), exact_scene), 1.0);
    });

    SampledCheck c;
    c.requested = int(pixels.size());
    double peak = 0, m_max = 0;
    for (const glm::dvec4& e : exact) peak = std::max({peak, e.r, e.g, e.b});
    for (const scene::Object& o : exact_scene.objects) m_max = std::max(m_max, o.material.shininess);
    // The float lighting's own error, as the tests allow it: 2^-16 + sqrt(m) 2^-20 of the peak,
    // and the rounding of a float sum of N + 2 terms, (N + 2) 2^-24 of the sum.
    c.rounding_allowance = std::ldexp(1.0, -16) + std::sqrt(m_max) * std::ldexp(1.0, -20);
    const double sum_rounding =
        double(exact_scene.point_lights.size() + exact_scene.directional_lights.size() + 2) * std::ldexp(1.0, -24);
    const bool bounded = frame.error_bound.size() == g.position.size();
    double sum = 0;
    for (size_t n = 0; n < pixels.size(); ++n) {
        if (exact[n].a == 0) continue;
        const size_t i = pixels[n];
        ++c.compared;
        const double bound = bounded ? double(frame.error_bound[i]) : 0.0;
        double worst = 0;
        bool over = bounded && !(std::isfinite(bound) && bound >= 0);
        for (int ch = 0; ch < 3; ++ch) {
            const double got = frame.color[4 * i + ch], want = exact[n][ch];
            const double diff = std::isfinite(got) ? std::abs(got - want) : HUGE_VAL;
            if (want > 0) worst = std::max(worst, diff / want);
            if (diff > (bound + sum_rounding) * want + c.rounding_allowance * peak) over = true;
        }
        c.max_relative = std::max(c.max_relative, worst);
        sum += worst;
        if (bounded) {
            c.max_bound = std::max(c.max_bound, bound);
            c.over_bound += over ? 1 : 0;
        }
    }
    c.mean_relative = c.compared ? sum / c.compared : 0.0;
    c.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return c;
}

}  // namespace render
