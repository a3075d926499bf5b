// The reference method: the CPU double-precision model on the decoded G-buffer.
#include "render/reference_shading.h"
#include <algorithm>
#include <mutex>

#include "model/area_light.h"
#include "model/parallel_rows.h"
#include "model/phong.h"

namespace render {

model::Surface gbuffer_surface(const GBufferContents& g, size_t i) {
    return {g.world_position(i), glm::dvec3(g.normal[i]), glm::dvec3(g.albedo[i]), glm::dvec3(g.specular[i]),
            double(g.normal[i].w)};
}

namespace {

// `shade` at every covered pixel, the scene's empty pixel elsewhere, rows on every hardware thread.
template <class Shade>
std::vector<glm::dvec4> shade_pixels(const GBufferContents& g, const scene::Scene& scene, const Shade& shade) {
    std::vector<glm::dvec4> out(size_t(g.width) * g.height);
    model::for_each_row(g.height, [&](int y) {
        for (int x = 0; x < g.width; ++x) {
            const size_t i = size_t(y) * g.width + x;
            out[i] = g.position[i].w == 0.0f ? glm::dvec4(model::empty_pixel(scene), 0.0)
                                             : glm::dvec4(shade(gbuffer_surface(g, i)), 1.0);
        }
    });
    return out;
}

}  // namespace

std::vector<glm::dvec4> shade_reference(const GBufferContents& g, const scene::Scene& scene) {
    return shade_pixels(g, scene, [&](const model::Surface& s) { return model::shade(s, scene); });
}

std::vector<glm::dvec4> shade_reference_integrals(const GBufferContents& g, const scene::PreparedScene& prepared,
                                                  double& error) {
    scene::Scene rest = prepared.scene();
    std::erase_if(rest.point_lights, [](const scene::PointLight& l) { return l.area_light >= 0; });
    std::mutex mutex;
    error = 0;
    return shade_pixels(g, rest, [&](const model::Surface& s) {
        glm::dvec3 e(0.0);
        const glm::dvec3 value = model::shade_with_area_lights(s, rest, prepared.area_lights(), &e);
        double relative = 0;
        for (int ch = 0; ch < 3; ++ch)
            if (e[ch] > 0) relative = std::max(relative, value[ch] > 0 ? e[ch] / value[ch] : HUGE_VAL);
        if (relative > 0) {
            const std::lock_guard lock(mutex);
            error = std::max(error, relative);
        }
        return value;
    });
}

}  // namespace render
