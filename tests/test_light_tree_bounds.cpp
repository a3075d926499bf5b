// The light tree's interval bounds (radiance_bounds in shaders/light_tree.glsl), run on the GPU
// through a probe shader (tests/shaders/light_tree_probe.comp), against the model's extremes over
// the box of light positions and the surface: what one light anywhere in the box gives any point
// of the surface must lie between `least` and `most`, and its specular part between theirs. The
// model (src/model/phong.cpp, double) is sampled at the box's corners, edges and inside, at every
// point of the surface; a sampled extreme beyond a bound is a bound that does not hold. So are the
// bounds of the specular kernel's gradient and Hessian (specular_derivative_bounds), against the
// kernel's own, in double, at the same samples. The bounds may be loose; whether they are tight
// enough to matter the image tests see (tests/test_light_tree.cpp).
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

constexpr size_t probe_results = 5;  // vec4s per case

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

// least, most, specular least, specular most (rgb), and the specular kernel's gradient and Hessian
// bounds (xy; -1 where they do not hold) per case, from the probe.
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
    const gpu::Buffer out = gpu::create_buffer(ctx, cases.size() * probe_results * sizeof(glm::vec4),
                                               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, gpu::BufferMemory::readback);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    render::bind_compute_step(ctx, cmd, pipeline, {frame.buffer, nodes_view.view, in.buffer, out.buffer});
    const shared::TreeCut push{1u, 0u, 0u, 0u};
    vkCmdPushConstants(cmd, pipeline.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, uint32_t(cases.size()), 1, 1);
    gpu::buffer_barrier(cmd, out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                        VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
    runner.submit_and_wait();
    const auto* got = static_cast<const glm::vec4*>(out.mapped);
    return std::vector<glm::vec4>(got, got + probe_results * cases.size());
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

// Phong's specular kernel of one light at q seen from the point p, per unit of colour and of
// gamma rho_s, with inverse-square attenuation: h = g B, g = n.d / r^3, B = max(s, 0)^m,
// s = w.d / r, d = q - p, w = 2 (n.v) n - v. Its gradient's length and its Hessian's spectral
// norm, in double, and s.
struct KernelDerivatives {
    double gradient, hessian, s;
};

double spectral_norm(const glm::dmat3& h) {
    dvec3 v = glm::normalize(dvec3(0.61, 0.72, 0.33));
    for (int i = 0; i < 200; ++i) {
        const dvec3 w = h * (h * v);
        if (glm::length(w) == 0) return 0;
        v = glm::normalize(w);
    }
    return glm::length(h * v);
}

KernelDerivatives specular_kernel(const SurfacePoint& p, dvec3 q) {
    const dvec3 n(p.normal), view(p.view), d = q - dvec3(p.position);
    const dvec3 w = 2.0 * glm::dot(n, view) * n - view;
    const double r = glm::length(d), r2 = r * r, nd = glm::dot(n, d), wd = glm::dot(w, d), m = p.shininess;
    const glm::dmat3 identity(1.0);
    const double g = nd / (r2 * r);
    const dvec3 grad_g = n / (r2 * r) - 3.0 * nd * d / (r2 * r2 * r);
    const glm::dmat3 hess_g = -3.0 * (glm::outerProduct(n, d) + glm::outerProduct(d, n)) / (r2 * r2 * r) -
                              3.0 * nd * identity / (r2 * r2 * r) +
                              15.0 * nd * glm::outerProduct(d, d) / (r2 * r2 * r2 * r);
    const double s = wd / r;
    const dvec3 grad_s = w / r - wd * d / (r2 * r);
    const glm::dmat3 hess_s = -(glm::outerProduct(w, d) + glm::outerProduct(d, w)) / (r2 * r) - wd * identity / (r2 * r) +
                              3.0 * wd * glm::outerProduct(d, d) / (r2 * r2 * r);
    double b = 1, b1 = 0, b2 = 0;  // B, and the factors of grad s and of its outer product in B's derivatives
    if (m > 0) {
        b = s > 0 ? std::pow(s, m) : 0;
        b1 = s > 0 ? m * std::pow(s, m - 1) : 0;
        b2 = s > 0 ? m * (m - 1) * std::pow(s, m - 2) : 0;
    }
    const dvec3 grad_b = b1 * grad_s;
    const glm::dmat3 hess_b = b2 * glm::outerProduct(grad_s, grad_s) + b1 * hess_s;
    const dvec3 grad_h = b * grad_g + g * grad_b;
    const glm::dmat3 hess_h =
        b * hess_g + glm::outerProduct(grad_g, grad_b) + glm::outerProduct(grad_b, grad_g) + g * hess_b;
    return {glm::length(grad_h), spectral_norm(hess_h), s};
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
// from matte to m = 10000; a light box in front, across the horizon, behind, and around the point;
// and on the flanks of glossy lobes. A pixel's view direction is any; a tile's points look at
// `camera`, as a tile's pixels do (Blinn-Phong's tile bound takes the view from there).
std::vector<Case> make_cases(glm::vec3 camera) {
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
                p.view = tile                                    ? glm::normalize(camera - p.position)
                         : glm::dot(to_camera, p.normal) > 0.05f ? to_camera
                                                                 : p.normal;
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
    // Small boxes on the flank of a glossy lobe, at angles about 1 / sqrt(m) from the mirrored
    // view direction, where B's own curvature, m (m - 1) s^(m-2) sin^2, outgrows the rest.
    for (const float m : {16.0f, 128.0f, 10000.0f})
        for (const double angle : {0.5, 1.0, 1.7, 2.5}) {
            SurfacePoint p;
            p.position = glm::vec3(0.1f, 0.0f, -0.2f);
            p.normal = glm::vec3(0.0f, 1.0f, 0.0f);
            p.view = glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
            p.albedo = glm::vec3(0.6f, 0.3f, 0.0f);
            p.specular = glm::vec3(0.5f, 1.0f, 0.0f);
            p.shininess = m;
            const dvec3 w = 2.0 * glm::dot(dvec3(p.normal), dvec3(p.view)) * dvec3(p.normal) - dvec3(p.view);
            const dvec3 across = glm::normalize(glm::cross(w, dvec3(0.0, 0.0, 1.0)));
            const double theta = angle / std::sqrt(double(m));
            const dvec3 centre = dvec3(p.position) + 1.5 * (std::cos(theta) * w + std::sin(theta) * across);
            const dvec3 half(1e-3 * theta * 1.5);
            cases.push_back({{p}, glm::vec3(centre - half), glm::vec3(centre + half)});
        }
    return cases;
}

// The specular kernel's derivatives at every sample within the probe's bounds of them, where it
// says they hold; for m < 2 (where B's gradient jumps at s = 0) only where s > 0 over the whole
// box. Returns the cases they hold in, and the closest approach to a bound, measured / bound.
struct DerivativeCheck {
    int cases = 0;
    double tightest_gradient = 0, tightest_hessian = 0;
};
DerivativeCheck check_derivative_bounds(const std::vector<Case>& cases, const std::vector<glm::vec4>& got,
                                        const std::string& what) {
    DerivativeCheck c;
    for (size_t n = 0; n < cases.size(); ++n) {
        const glm::dvec2 bound(got[probe_results * n + 4]);
        if (bound.x < 0) continue;
        ++c.cases;
        for (const SurfacePoint& p : cases[n].points)
            for (const dvec3& light : box_samples(cases[n].lo, cases[n].hi)) {
                const KernelDerivatives k = specular_kernel(p, light);
                EXPECT_FALSE(p.shininess > 0 && p.shininess < 2 && k.s <= 0)
                    << what << ", case " << n << ": the bound claimed across the lobe's edge at m " << p.shininess;
                // A few ulps of float, and what float cannot hold (an s^m far below its smallest).
                EXPECT_LE(k.gradient, bound.x * (1.0 + 1e-5) + 1e-30) << what << ", case " << n << ": gradient";
                EXPECT_LE(k.hessian, bound.y * (1.0 + 1e-5) + 1e-30) << what << ", case " << n << ": Hessian";
                if (bound.x > 0) c.tightest_gradient = std::max(c.tightest_gradient, k.gradient / bound.x);
                if (bound.y > 0) c.tightest_hessian = std::max(c.tightest_hessian, k.hessian / bound.y);
            }
    }
    return c;
}

void check_bounds(const scene::Scene& s, const std::string& what) {
    const std::vector<Case> cases = make_cases(glm::vec3(s.camera.position));
    const std::vector<glm::vec4> got = probe(cases, s);
    if (s.shading.specular == scene::SpecularModel::phong &&
        s.attenuation.model == scene::AttenuationModel::inverse_square) {
        const DerivativeCheck d = check_derivative_bounds(cases, got, what);
        std::printf(
            "%s: specular derivative bounds in %d of %zu cases, measured / bound up to %.2f (gradient), %.2f "
            "(Hessian)\n",
            what.c_str(), d.cases, cases.size(), d.tightest_gradient, d.tightest_hessian);
        EXPECT_GT(d.cases, int(cases.size()) / 4) << what;
        // Some case comes close to each bound: a bound made looser than it needs is seen too.
        EXPECT_GT(d.tightest_gradient, 0.5) << what;
        EXPECT_GT(d.tightest_hessian, 0.5) << what;
    } else if (s.shading.specular == scene::SpecularModel::blinn_phong) {
        // A tile's n.h is bounded from its boxes' cones, not by [0, 1]: away from a glossy lobe its
        // specular bound falls far below its diffuse one.
        int narrow = 0;
        for (size_t n = 0; n < cases.size(); ++n) {
            EXPECT_LT(got[probe_results * n + 4].x, 0.0f) << what << ", case " << n << ": Phong's bounds for Blinn-Phong";
            const double specular_most = got[probe_results * n + 3].g,
                         diffuse_most = got[probe_results * n + 1].g - specular_most;
            narrow += cases[n].points.size() > 1 && cases[n].points[0].shininess >= 128 && diffuse_most > 0 &&
                      specular_most < 1e-3 * diffuse_most;
        }
        std::printf("%s: %d tile cases whose n.h bound keeps the lobe's specular far below the diffuse\n", what.c_str(),
                    narrow);
        EXPECT_GT(narrow, 3) << what;
    }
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
        const glm::dvec3 bound_least(got[probe_results * n]), bound_most(got[probe_results * n + 1]);
        const glm::dvec3 bound_specular_least(got[probe_results * n + 2]);
        const glm::dvec3 bound_specular_most(got[probe_results * n + 3]);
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
