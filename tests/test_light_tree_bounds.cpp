// The light tree's interval bounds (radiance_bounds in shaders/light_tree.glsl), run on the GPU
// through a probe shader (tests/shaders/light_tree_probe.comp), against the model's extremes over
// the box of light positions and the surface: what one light anywhere in the box gives any point
// of the surface must lie between `least` and `most`, and its specular part between theirs. The
// model (src/model/phong.cpp, double) is sampled at the box's corners, edges and inside, at every
// point of the surface; a sampled extreme beyond a bound is a bound that does not hold. The
// bounds may be loose; whether they are tight enough to matter the image tests see
// (tests/test_light_tree.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gpu/commands.h"
#include "gpu/context.h"
#include "gpu_test_support.h"
#include "light_tree_probe_comp.h"
#include "model/phong.h"
#include "render/compute_step.h"
#include "render/frame_params.h"
#include "shared.h"

namespace {

using glm::dvec3;
using test_support::gpu;

class LightTreeBounds : public test_support::GpuTest {};

struct ProbeCase {
    shared::TileSurface surface;
    glm::vec4 lo, hi;
};
static_assert(sizeof(ProbeCase) == sizeof(shared::TileSurface) + 32, "ProbeCase as the probe shader's");

// One point of a surface as the lighting pass reads it.
struct SurfacePoint {
    glm::vec3 position, normal, view;  // normal and view unit length
    glm::vec3 albedo, specular;
    float shininess;
};

struct Case {
    std::vector<SurfacePoint> points;  // the tile's pixels, or one
    glm::vec3 lo, hi;
};

// The surface's boxes as tile_surface.comp builds them (a single point: as pixel_surface).
shared::TileSurface boxes(const std::vector<SurfacePoint>& points) {
    shared::TileSurface t{};
    const glm::vec4 empty_lo(3.0e38f), empty_hi(-3.0e38f);
    t.lo = t.normal_lo = t.mirror_lo = t.albedo_lo = t.specular_lo = empty_lo;
    t.hi = t.normal_hi = t.mirror_hi = t.albedo_hi = t.specular_hi = empty_hi;
    for (const SurfacePoint& p : points) {
        const glm::vec4 position(p.position, 0.0f), albedo(p.albedo, p.shininess), specular(p.specular, 0.0f);
        const glm::vec4 normal(p.normal, 0.0f), mirror(2.0f * glm::dot(p.normal, p.view) * p.normal - p.view, 0.0f);
        t.lo = glm::min(t.lo, position), t.hi = glm::max(t.hi, position);
        t.albedo_lo = glm::min(t.albedo_lo, albedo), t.albedo_hi = glm::max(t.albedo_hi, albedo);
        t.specular_lo = glm::min(t.specular_lo, specular), t.specular_hi = glm::max(t.specular_hi, specular);
        t.normal_lo = glm::min(t.normal_lo, normal), t.normal_hi = glm::max(t.normal_hi, normal);
        t.mirror_lo = glm::min(t.mirror_lo, mirror), t.mirror_hi = glm::max(t.mirror_hi, mirror);
    }
    return t;
}

// least, most, specular least, specular most (rgb) per case, from the probe.
std::vector<glm::vec4> probe(const std::vector<Case>& cases, const scene::Scene& s) {
    const gpu::Context& ctx = *gpu().ctx;
    using namespace gpu::binding;
    static constexpr gpu::Binding bindings[] = {
        {uniform, "FrameBlock"}, {texels, "nodes"}, {storage, "Cases"}, {storage, "Results"}};
    const gpu::Pipeline pipeline = render::create_compute_step(ctx, "light_tree_probe", shader_light_tree_probe_comp,
                                                               bindings, sizeof(shared::TreeCut));
    const shared::FrameParams params = render::make_frame_params(s, 1, glm::dvec3(0.0));
    const gpu::Buffer frame =
        gpu::create_buffer(ctx, sizeof params, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, gpu::BufferMemory::uniform);
    std::memcpy(frame.mapped, &params, sizeof params);
    const gpu::Buffer nodes =
        gpu::upload_buffer(ctx, std::vector<glm::vec4>(16, glm::vec4(0.0f)), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                           VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
    const gpu::BufferView nodes_view = gpu::create_texel_view(ctx, nodes, VK_FORMAT_R32G32B32A32_SFLOAT);
    std::vector<ProbeCase> input;
    for (const Case& c : cases) input.push_back({boxes(c.points), glm::vec4(c.lo, 0.0f), glm::vec4(c.hi, 0.0f)});
    const gpu::Buffer in = gpu::create_buffer(ctx, input.size() * sizeof(ProbeCase), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                              gpu::BufferMemory::uniform);
    std::memcpy(in.mapped, input.data(), input.size() * sizeof(ProbeCase));
    const gpu::Buffer out = gpu::create_buffer(ctx, cases.size() * 4 * sizeof(glm::vec4),
                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::BufferMemory::readback);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    render::bind_compute_step(ctx, cmd, pipeline, {frame.buffer, nodes_view.view, in.buffer, out.buffer});
    const shared::TreeCut push{glm::uvec4(1u, 0u, 0u, 0u)};
    vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, uint32_t(cases.size()), 1, 1);
    gpu::buffer_barrier(cmd, out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    runner.submit_and_wait();
    const auto* got = static_cast<const glm::vec4*>(out.mapped);
    return std::vector<glm::vec4>(got, got + 4 * cases.size());
}

// What one light of unit colour at `light` gives the point, as the model has it: all, and the
// specular part alone.
void model_light(const SurfacePoint& p, dvec3 light, const scene::Scene& s, dvec3& all, dvec3& specular) {
    const dvec3 d = light - dvec3(p.position);
    const double r = glm::length(d);
    const dvec3 l = r > 0 ? d / r : dvec3(p.normal);
    const dvec3 radiance(model::attenuation(s.attenuation, r));
    model::Surface surface{dvec3(p.position), dvec3(p.normal), dvec3(p.albedo), dvec3(p.specular), double(p.shininess)};
    all = model::direct(surface, dvec3(p.normal), dvec3(p.view), l, radiance, s.shading);
    surface.albedo = dvec3(0.0);
    specular = model::direct(surface, dvec3(p.normal), dvec3(p.view), l, radiance, s.shading);
}

// Light positions in [lo, hi]: a 5x5x5 grid (corners, edges, faces, inside).
std::vector<dvec3> box_samples(glm::vec3 lo, glm::vec3 hi) {
    std::vector<dvec3> out;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) out.push_back(dvec3(lo) + dvec3(hi - lo) * dvec3(i, j, k) / 4.0);
    return out;
}

// Cases: one pixel or a tile of 3x3 points, at varied distances and sizes of the box, materials
// from matte to m = 10000; a light box in front, across the horizon, behind, and around the point.
std::vector<Case> make_cases() {
    std::vector<Case> cases;
    uint64_t state = 12345;
    const auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) * 0x1.0p-53;
    };
    const auto unit = [&](dvec3 around, double spread) {
        const dvec3 u = glm::normalize(around + spread * dvec3(next() - 0.5, next() - 0.5, next() - 0.5));
        return glm::vec3(u);
    };
    const float shininess[] = {0.0f, 1.0f, 16.0f, 128.0f, 10000.0f};
    for (int n = 0; n < 240; ++n) {
        const bool tile = n % 2 == 1;
        const dvec3 normal(0.0, 1.0, 0.0), base(next() * 2.0 - 1.0, 0.0, next() * 2.0 - 1.0);
        const glm::vec3 to_camera = unit(dvec3(0.0, 1.0, 0.6), 1.0);
        const float m = shininess[n % 5];
        Case c;
        const int side = tile ? 3 : 1;
        for (int i = 0; i < side; ++i)
            for (int j = 0; j < side; ++j) {
                SurfacePoint p;
                p.position = glm::vec3(base + dvec3(i, 0.02 * j, j) * 0.05);
                p.normal = tile ? unit(normal, 0.4) : glm::vec3(normal);
                p.view = glm::dot(to_camera, p.normal) > 0.05f ? to_camera : p.normal;
                p.albedo = glm::vec3(0.6f, 0.3f, 0.0f);
                p.specular = glm::vec3(0.5f, 1.0f, 0.0f);
                p.shininess = m;
                c.points.push_back(p);
            }
        // Box: its centre at a distance from 0.02 to 20 (a few around the point itself), in any
        // direction (behind the surface too), its size up to that distance.
        const double distance = n % 17 == 0 ? 0.0 : 0.02 * std::pow(1000.0, next());
        const dvec3 centre = base + distance * dvec3(unit(dvec3(0.0, 0.3, 0.0), 2.0));
        const dvec3 half = distance * dvec3(next(), next(), next()) * 0.5 + 1e-3;
        c.lo = glm::vec3(centre - half);
        c.hi = glm::vec3(centre + half);
        cases.push_back(c);
    }
    return cases;
}

void check_bounds(const scene::Scene& s, const std::string& what) {
    const std::vector<Case> cases = make_cases();
    const std::vector<glm::vec4> got = probe(cases, s);
    int checked = 0;
    for (size_t n = 0; n < cases.size(); ++n) {
        dvec3 least(1e300), most(0.0), specular_least(1e300), specular_most(0.0);
        for (const SurfacePoint& p : cases[n].points)
            for (const dvec3& light : box_samples(cases[n].lo, cases[n].hi)) {
                dvec3 all, specular;
                model_light(p, light, s, all, specular);
                least = glm::min(least, all), most = glm::max(most, all);
                specular_least = glm::min(specular_least, specular), specular_most = glm::max(specular_most, specular);
            }
        const glm::dvec3 bound_least(got[4 * n]), bound_most(got[4 * n + 1]);
        const glm::dvec3 bound_specular_least(got[4 * n + 2]), bound_specular_most(got[4 * n + 3]);
        for (int ch = 0; ch < 3; ++ch) {
            // float's rounding of the bound's factors: a few ulps of each.
            const auto above = [](double bound, double value) { return bound >= value * (1.0 - 1e-5) - 1e-30; };
            const auto below = [](double bound, double value) { return bound <= value * (1.0 + 1e-5) + 1e-30; };
            EXPECT_TRUE(std::isfinite(bound_most[ch]) && std::isfinite(bound_least[ch])) << what << ", case " << n;
            EXPECT_TRUE(above(bound_most[ch], most[ch]))
                << what << ", case " << n << ", channel " << ch << ": most " << bound_most[ch] << " < " << most[ch];
            EXPECT_TRUE(below(bound_least[ch], least[ch]))
                << what << ", case " << n << ", channel " << ch << ": least " << bound_least[ch] << " > " << least[ch];
            EXPECT_TRUE(above(bound_specular_most[ch], specular_most[ch]))
                << what << ", case " << n << ", channel " << ch << ": specular most " << bound_specular_most[ch] << " < "
                << specular_most[ch];
            EXPECT_TRUE(below(bound_specular_least[ch], specular_least[ch]))
                << what << ", case " << n << ", channel " << ch << ": specular least " << bound_specular_least[ch] << " > "
                << specular_least[ch];
            checked += most[ch] > 0 ? 1 : 0;
        }
    }
    EXPECT_GT(checked, int(cases.size())) << what << ": most cases are lit";
}

TEST_F(LightTreeBounds, HoldOverTheBoxAndTheSurface) {
    scene::Scene s = test_support::small_scene(8, 8);
    for (auto specular : {scene::SpecularModel::phong, scene::SpecularModel::blinn_phong}) {
        s.shading.specular = specular;
        const std::string model = specular == scene::SpecularModel::phong ? "Phong" : "Blinn-Phong";
        s.attenuation = {};
        check_bounds(s, model + ", inverse square");
        s.attenuation.model = scene::AttenuationModel::polynomial;
        s.attenuation.kc = 1.0, s.attenuation.kl = 0.5, s.attenuation.kq = 0.25;
        check_bounds(s, model + ", polynomial");
        s.attenuation.model = scene::AttenuationModel::none;
        check_bounds(s, model + ", no attenuation");
    }
}

}  // namespace
