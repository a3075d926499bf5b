// The reference method: the CPU double-precision model on the decoded G-buffer.
#include <algorithm>
#include <thread>

#include "model/phong.h"
#include "render/renderer.h"

namespace render {

std::vector<glm::dvec4> shade_reference(const GBufferContents& g, const scene::Scene& scene) {
    std::vector<glm::dvec4> out(size_t(g.width) * g.height);
    const auto shade_rows = [&](int first, int step) {
        for (int y = first; y < g.height; y += step) {
            for (int x = 0; x < g.width; ++x) {
                const size_t i = size_t(y) * g.width + x;
                if (g.position[i].w == 0.0f) {
                    out[i] = glm::dvec4(model::empty_pixel(scene), 0.0);
                    continue;
                }
                const model::Surface s{g.world_position(i), glm::dvec3(g.normal[i]), glm::dvec3(g.albedo[i]),
                                       glm::dvec3(g.specular[i]), double(g.normal[i].w)};
                out[i] = glm::dvec4(model::shade(s, scene), 1.0);
            }
        }
    };
    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
    std::vector<std::jthread> workers;
    for (int t = 1; t < threads; ++t) workers.emplace_back(shade_rows, t, threads);
    shade_rows(0, threads);
    return out;
}

}  // namespace render
