// The reference method: the CPU double-precision model on the decoded G-buffer.
#include "render/reference_shading.h"
#include "model/parallel_rows.h"
#include "model/phong.h"

namespace render {

model::Surface gbuffer_surface(const GBufferContents& g, size_t i) {
    return {g.world_position(i), glm::dvec3(g.normal[i]), glm::dvec3(g.albedo[i]), glm::dvec3(g.specular[i]),
            double(g.normal[i].w)};
}

std::vector<glm::dvec4> shade_reference(const GBufferContents& g, const scene::Scene& scene) {
    std::vector<glm::dvec4> out(size_t(g.width) * g.height);
    model::for_each_row(g.height, [&](int y) {
        for (int x = 0; x < g.width; ++x) {
            const size_t i = size_t(y) * g.width + x;
            if (g.position[i].w == 0.0f) {
                out[i] = glm::dvec4(model::empty_pixel(scene), 0.0);
                continue;
            }
            out[i] = glm::dvec4(model::shade(gbuffer_surface(g, i), scene), 1.0);
        }
    });
    return out;
}

}  // namespace render
