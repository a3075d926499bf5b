#include "gpu_test_support.h"

#include <fstream>
#include <iterator>

#include <algorithm>
#include <cmath>

#include "render/reference_shading.h"
#include "scene/meshes.h"

namespace test_support {

Gpu& gpu() {
    static Gpu instance = [] {
        Gpu g;
        g.ctx = gpu::create_context({"", true});
        g.renderer = std::make_unique<render::Renderer>(*g.ctx);
        return g;
    }();
    return instance;
}

render::Frame render_with(const scene::PreparedScene& s, render::Method method, bool fp16) {
    render::RenderOptions o{method};
    o.gbuffer_fp16 = fp16;
    return gpu().renderer->render(s, o);
}

std::vector<unsigned char> read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

Comparison compare_with_model(const render::Frame& frame, const scene::PreparedScene& scene) {
    return compare_with_reference(frame.color, render::shade_reference(frame.gbuffer, scene.scene()));
}

Comparison compare_with_reference(const std::vector<float>& color, const std::vector<glm::dvec4>& reference) {
    Comparison c;
    for (size_t i = 0; i < reference.size(); ++i) {
        c.covered_pixels += reference[i].a > 0 ? 1 : 0;
        if (!std::isfinite(color[4 * i + 3])) ++c.non_finite;
        if (color[4 * i + 3] != float(reference[i].a)) ++c.coverage_mismatches;
        for (int ch = 0; ch < 3; ++ch) {
            const double gpu_value = color[4 * i + ch];
            if (!std::isfinite(gpu_value)) {
                ++c.non_finite;
                continue;
            }
            c.peak = std::max(c.peak, reference[i][ch]);
            c.max_abs_error = std::max(c.max_abs_error, std::abs(gpu_value - reference[i][ch]));
        }
    }
    c.max_relative_error = c.peak > 0 ? c.max_abs_error / c.peak : c.max_abs_error;
    return c;
}

FloatMesh gpu_mesh(const scene::Object& object, glm::dvec3 origin) {
    const scene::Mesh m = scene::world_mesh(object);
    FloatMesh out{{}, {}, m.indices};
    for (const auto& p : m.positions) out.positions.push_back(origin + glm::dvec3(glm::vec3(p - origin)));
    for (const auto& n : m.normals) out.normals.push_back(glm::dvec3(glm::vec3(n)));
    return out;
}

glm::dvec3 barycentric(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double area2 = glm::dot(n, n);
    if (area2 == 0.0) return glm::dvec3(-1.0);
    const double u = glm::dot(glm::cross(c - b, p - b), n) / area2;
    const double v = glm::dot(glm::cross(a - c, p - c), n) / area2;
    return {u, v, 1.0 - u - v};
}

// From the error analysis in docs/model.md: the specular power turns a direction error of about
// 26 ulps into at most 0.61 sqrt(m) times that (= 2^-20 sqrt(m)); 2^-16 for everything else.
double lighting_tolerance(const scene::Scene& scene) {
    double m_max = 0.0;
    for (const scene::Object& o : scene.objects) m_max = std::max(m_max, o.material.shininess);
    return std::ldexp(1.0, -16) + std::sqrt(m_max) * std::ldexp(1.0, -20);
}

scene::Scene small_scene(int width, int height) {
    scene::Scene s;
    s.source = "<test>";
    s.width = width;
    s.height = height;
    s.camera.position = {0.0, 3.0, 5.0};
    s.camera.target = {0.0, 0.5, 0.0};
    s.shading.ambient = {0.1, 0.1, 0.1};
    scene::Object plane;
    plane.kind = scene::MeshKind::plane;
    plane.size = 8.0;
    plane.tessellation = 4;
    plane.material = {{0.6, 0.6, 0.6}, {0.5, 0.5, 0.5}, 8.0};
    scene::Object sphere;
    sphere.kind = scene::MeshKind::sphere;
    sphere.radius = 1.0;
    sphere.tessellation = 24;
    sphere.translation = {0.0, 1.0, 0.0};
    sphere.material = {{0.8, 0.3, 0.2}, {1.0, 1.0, 1.0}, 64.0};
    s.objects = {plane, sphere};
    s.point_lights.push_back({{2.0, 3.0, 2.0}, {4.0, 4.0, 4.0}, std::nullopt});
    return s;
}

}  // namespace test_support
