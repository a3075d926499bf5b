// The light tree (deferred-tree, docs/methods.md): its host build, and the cut's images against
// the exact ones. The exact image is the CPU double model on the same G-buffer with every light at
// full reach (what deferred-naive at cutoff 0 approximates in float), never the method itself.
//
// What must hold, per pixel: |tree - exact| <= E x exact + tolerance, where the tolerance is the
// lighting pass's own (test_support::lighting_tolerance, relative to the peak) plus N x 2^-24 of
// the pixel (the rounding of a float sum of N positive terms, which the cut sums in tree order).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include <gtest/gtest.h>

#include "gpu/barriers.h"
#include "gpu/commands.h"
#include "gpu_test_support.h"
#include "render/light_tree.h"
#include "render/light_tree_refit_pass.h"
#include "render/reference_shading.h"
#include "render/renderer.h"
#include "render/reports.h"
#include "render/view.h"
#include "scene/lights.h"
#include "scene/scene_file.h"
#include "shared.h"

namespace {

using test_support::gpu;

class LightTree : public test_support::GpuTest {};

// The leaves below node k.
void leaves_below(const render::LightTreeNodes& t, uint32_t k, std::vector<uint32_t>& out) {
    if (k >= t.leaf_base) {
        if (t.nodes[k].hi_count.w == 1) out.push_back(k);
        return;
    }
    leaves_below(t, 2 * k, out);
    leaves_below(t, 2 * k + 1, out);
}

// Node k's moments (GpuNodeSpread) against their definition, in double over its leaves: the
// first and second per channel to float's rounding (within what the rounding terms say), the
// third and the rounding terms never below what they bound. `third_tight`: the third moment also
// no more than its definition (the host's build and the GPU's refit up to
// TREE_REFIT_DIRECT_HEIGHT; above, the refit's is a bound from its children's).
void check_moments(const render::LightTreeNodes& t, uint32_t k, bool third_tight = true) {
    std::vector<uint32_t> leaves;
    leaves_below(t, k, leaves);
    const shared::GpuNodeSpread& m = t.spreads[k];
    const glm::dvec3 c(glm::vec3(t.nodes[k].position_range));
    glm::dvec3 third(0.0), first[3]{};
    glm::dmat3 spread[3]{glm::dmat3(0.0), glm::dmat3(0.0), glm::dmat3(0.0)};
    // The leaves hold the lights' colours rounded to float, the build summed them in double: each
    // moment agrees to 2^-23 of the sum of its terms' magnitudes.
    glm::dvec3 magnitude(0.0);  // sum max(L_i) |p_i - c|^p, p = 1, 2, 3
    for (uint32_t leaf : leaves) {
        const glm::dvec3 d = glm::dvec3(glm::vec3(t.nodes[leaf].position_range)) - c;
        const glm::dvec3 color(glm::vec3(t.nodes[leaf].color_type));
        for (int ch = 0; ch < 3; ++ch) {
            first[ch] += color[ch] * d;
            spread[ch] += color[ch] * glm::outerProduct(d, d);
        }
        third += color * std::pow(glm::length(d), 3.0);
        const double r = glm::length(d), most = std::max({color.r, color.g, color.b});
        magnitude += most * glm::dvec3(r, r * r, r * r * r);
    }
    const glm::dvec3 slack = std::ldexp(1.0, -23) * magnitude + 1e-30;
    for (int ch = 0; ch < 3; ++ch) {
        const glm::dvec3 f(m.channel[2 * ch].w, m.channel[2 * ch + 1].w, m.first_z[ch]);
        const double summed = t.nodes[k].color_type[ch];
        EXPECT_LE(glm::length(f - first[ch]), m.first_z.w * summed * (1.0 + 1e-6) + slack.x)
            << "node " << k << ", channel " << ch << ": first moment";
        const glm::dvec3 diagonal(m.channel[2 * ch]), off(m.channel[2 * ch + 1]);
        const glm::dvec3 e = diagonal - glm::dvec3(spread[ch][0][0], spread[ch][1][1], spread[ch][2][2]);
        const glm::dvec3 o = off - glm::dvec3(spread[ch][0][1], spread[ch][0][2], spread[ch][1][2]);
        EXPECT_LE(std::sqrt(glm::dot(e, e) + 2.0 * glm::dot(o, o)), m.third.w * summed * (1.0 + 1e-6) + slack.y)
            << "node " << k << ", channel " << ch << ": spread";
        EXPECT_GE(double(m.third[ch]), third[ch] - slack.z) << "node " << k << ", channel " << ch << ": third moment";
        if (third_tight) {
            EXPECT_LE(double(m.third[ch]), third[ch] * (1.0 + 1e-6) + slack.z) << "node " << k << ": third moment, tight";
        }
    }
}

// Checks the tree's invariants below node k and returns the lights it holds; the third moments
// tight below node index `loose_below` (check_moments).
int check_subtree(const render::LightTreeNodes& t, uint32_t k, int depth, int& max_depth, uint32_t loose_below = 0) {
    const shared::GpuTreeNode& n = t.nodes[k];
    const int count = int(n.hi_count.w);
    max_depth = std::max(max_depth, depth);
    if (k >= t.leaf_base) {
        EXPECT_LE(count, 1) << "leaf " << k;
        return count;
    }
    const shared::GpuTreeNode &a = t.nodes[2 * k], &b = t.nodes[2 * k + 1];
    const int below = check_subtree(t, 2 * k, depth + 1, max_depth, loose_below) +
                      check_subtree(t, 2 * k + 1, depth + 1, max_depth, loose_below);
    EXPECT_EQ(count, below) << "node " << k;
    if (count == 0) return 0;
    for (const shared::GpuTreeNode* child : {&a, &b}) {
        if (child->hi_count.w == 0) continue;
        EXPECT_TRUE(glm::all(glm::lessThanEqual(glm::vec3(n.lo_reach), glm::vec3(child->lo_reach))) &&
                    glm::all(glm::lessThanEqual(glm::vec3(child->hi_count), glm::vec3(n.hi_count))))
            << "node " << k << "'s box holds its children's";
    }
    const glm::vec3 sum = glm::vec3(a.color_type) * (a.hi_count.w > 0 ? 1.0f : 0.0f) +
                          glm::vec3(b.color_type) * (b.hi_count.w > 0 ? 1.0f : 0.0f);
    EXPECT_NEAR(n.color_type.r, sum.r, 1e-5 * sum.r) << "node " << k << "'s colour is its children's sum";
    const glm::vec3 rep(n.position_range);
    EXPECT_TRUE(glm::all(glm::lessThanEqual(glm::vec3(n.lo_reach), rep)) &&
                glm::all(glm::lessThanEqual(rep, glm::vec3(n.hi_count))))
        << "node " << k << "'s representative lies in its box";
    if (count > 1) check_moments(t, k, k >= loose_below);
    return count;
}

TEST_F(LightTree, BuildHoldsEveryLightOnceBalanced) {
    for (int count : {0, 1, 2, 3, 5, 1000, 4097}) {
        std::vector<scene::PointLight> lights;
        for (int i = 0; i < count; ++i) {
            const double u = std::sin(i * 12.9898) * 43758.5453;
            lights.push_back({{u - std::floor(u), std::cos(i * 0.7) * 10, i * 0.01},
                              {1.0 + i % 3, 0.5, 0.25},
                              i % 7 == 0 ? std::optional<double>(2.0) : std::nullopt});
        }
        const render::LightTreeNodes t = render::build_light_tree(lights, {1.0, 2.0, 3.0});
        ASSERT_GE(t.leaf_base, uint32_t(std::max(count, 1)));
        ASSERT_LT(t.leaf_base, uint32_t(2 * std::max(count, 1)));
        EXPECT_EQ(t.spreads.size(), size_t(t.leaf_base)) << "a spread for each node above the leaves, none for a leaf";
        int depth = 0;
        EXPECT_EQ(check_subtree(t, 1, 0, depth), count);
        EXPECT_EQ(1u << depth, t.leaf_base) << "complete: every leaf at the same depth";
        // Each light in exactly one leaf, bit for bit as upload_lights rounds it.
        std::map<std::tuple<float, float, float>, int> seen;
        for (uint32_t k = t.leaf_base; k < 2 * t.leaf_base; ++k)
            if (t.nodes[k].hi_count.w == 1)
                ++seen[{t.nodes[k].position_range.x, t.nodes[k].position_range.y, t.nodes[k].position_range.z}];
        for (const scene::PointLight& l : lights) {
            const glm::vec3 p(l.position - glm::dvec3(1.0, 2.0, 3.0));
            EXPECT_EQ(seen[std::make_tuple(p.x, p.y, p.z)], 1);
        }
        if (count > 7) {
            EXPECT_EQ(t.nodes[1].lo_reach.w, float(TREE_REACH_MIXED)) << "some lights have a range, some not";
        }
    }
}

struct BoundCheck {
    // max over pixels and channels of (|tree - exact| - b exact - tolerance) / peak, b the pixel's
    // reported bound (Frame::error_bound): <= 0 holds
    double worst_excess = 0;
    double max_reported = 0;  // the greatest reported bound, which must be <= E
    // max over pixels and channels of |tree - exact| / (b exact), where b exact is well above the
    // float tolerance: how closely the scene reaches its bound
    double tightest = 0;
    double max_relative = 0;  // max |tree - exact| / exact where exact > 0
    double rmse_over_peak = 0;
    double mean_signed_relative = 0;  // mean (tree - exact) / exact, channels summed, where exact > 0
    int pixels = 0, non_finite = 0;
};

BoundCheck check_bound(const render::Frame& tree, const scene::Scene& s) {
    scene::Scene unlimited = s;
    unlimited.attenuation.cutoff = 0;
    const scene::PreparedScene prepared = scene::prepare(unlimited);
    const scene::Scene& exact_scene = prepared.scene();
    const std::vector<glm::dvec4> exact = render::shade_reference(tree.gbuffer, exact_scene);
    double peak = 0;
    for (const glm::dvec4& e : exact) peak = std::max({peak, e.r, e.g, e.b});
    const double tolerance = test_support::lighting_tolerance(s) * peak;
    const double sum_rounding = double(exact_scene.point_lights.size() + 2) * std::ldexp(1.0, -24);
    BoundCheck c;
    EXPECT_EQ(tree.error_bound.size(), exact.size()) << "deferred-tree reports its bound at every pixel";
    double squares = 0, signed_sum = 0;
    int signed_pixels = 0;
    for (size_t i = 0; i < exact.size(); ++i) {
        for (int ch = 0; ch < 3; ++ch) c.non_finite += std::isfinite(tree.color[4 * i + ch]) ? 0 : 1;
        if (exact[i].a == 0) continue;
        const double bound = i < tree.error_bound.size() ? double(tree.error_bound[i]) : HUGE_VAL;
        if (!std::isfinite(bound) || bound < 0) ++c.non_finite;
        c.max_reported = std::max(c.max_reported, bound);
        ++c.pixels;
        const double e = exact[i].r + exact[i].g + exact[i].b;
        if (e > 0) {
            signed_sum += (double(tree.color[4 * i]) + tree.color[4 * i + 1] + tree.color[4 * i + 2] - e) / e;
            ++signed_pixels;
        }
        for (int ch = 0; ch < 3; ++ch) {
            const double diff = std::abs(double(tree.color[4 * i + ch]) - exact[i][ch]);
            squares += diff * diff;
            const double allowed = (bound + sum_rounding) * exact[i][ch] + tolerance;
            c.worst_excess = std::max(c.worst_excess, (diff - allowed) / peak);
            if (bound * exact[i][ch] > 100.0 * tolerance) c.tightest = std::max(c.tightest, diff / (bound * exact[i][ch]));
            if (exact[i][ch] > 0) c.max_relative = std::max(c.max_relative, diff / exact[i][ch]);
        }
    }
    c.rmse_over_peak = c.pixels ? std::sqrt(squares / (3.0 * c.pixels)) / peak : 0;
    c.mean_signed_relative = signed_pixels ? signed_sum / signed_pixels : 0;
    return c;
}

// What every render of the tree must give: finite values, the measured error within the reported
// bound at every pixel, the reported bound within E (up to the float arithmetic of the proof).
void expect_bound_holds(const BoundCheck& c, double error, const std::string& what) {
    EXPECT_EQ(c.non_finite, 0) << what;
    EXPECT_GT(c.pixels, 0) << what;
    EXPECT_LE(c.worst_excess, 0.0) << what << ": measured error beyond the reported bound";
    EXPECT_LE(c.max_reported, error * (1.0 + 1e-5)) << what << ": reported bound beyond E";
}

// The cut at any light count (Scene::tree_min_lights 0), where not every light has a range.
render::Frame render_tree(scene::Scene s, double error, uint32_t pool_entries = 0) {
    s.tree_error = error;
    s.tree_min_lights = 0;
    render::RenderOptions o{render::Method::deferred_tree};
    o.pool_entries = pool_entries;
    render::Frame f = gpu().renderer->render(scene::prepare(std::move(s)), o);
    EXPECT_TRUE(f.shaded_as == render::Method::deferred_tree || f.shaded_as == render::Method::deferred)
        << "the tree fell back to every light: " << f.tree_fallback;
    return f;
}

// Lights over the small scene: a dense cluster just above the floor, the rest spread over `spread`
// units around it (most of them far away), all without range.
scene::Scene stress_scene(int count, double spread, int width = 64, int height = 40) {
    scene::Scene s = test_support::small_scene(width, height);
    s.point_lights.clear();
    for (int i = 0; i < count; ++i) {
        const double u = std::sin(i * 12.9898 + 1.0) * 43758.5453, v = std::sin(i * 78.233) * 12345.678;
        const double a = u - std::floor(u), b = v - std::floor(v);
        const bool cluster = i % 4 == 0;
        const glm::dvec3 p = cluster
                                 ? glm::dvec3(1.5 + 0.3 * a, 0.05 + 0.1 * b, 0.5 + 0.3 * std::cos(i))
                                 : glm::dvec3((a - 0.5) * spread, 0.2 + b * spread * 0.1, std::sin(i * 3.1) * spread * 0.5);
        s.point_lights.push_back({p, glm::dvec3(0.5 + a, 0.5 + b, 1.0) * (4.0 / count), std::nullopt});
    }
    return s;
}

TEST_F(LightTree, ErrorStaysWithinTheBoundOnStressScenes) {
    for (int count : {1, 2, 3, 1000, 20000})
        for (double spread : {10.0, 1e4}) {
            const scene::Scene s = stress_scene(count, spread);
            for (double error : {0.0, 0.02, 0.2}) {
                const render::Frame f = render_tree(s, error);
                const BoundCheck c = check_bound(f, s);
                std::printf(
                    "%6d lights, spread %g, E %.2f: cut %.1f (max %d), overflow %d, own-cut pixels %llu, max rel %.2e "
                    "(bound %.2e), rmse %.2e peak\n",
                    count, spread, error, f.stats.mean_lights_per_tile, f.stats.max_lights_per_tile, f.stats.overflow_tiles,
                    static_cast<unsigned long long>(f.stats.own_cut_pixels), c.max_relative, c.max_reported,
                    c.rmse_over_peak);
                expect_bound_holds(
                    c, error,
                    std::to_string(count) + " lights, spread " + std::to_string(spread) + ", E " + std::to_string(error));
            }
        }
}

// Oriented lights (area lights' samples, and single ones facing every way), alone and among
// isotropic ones: each node's emitter cosine is bounded by its cone, so the bound holds; a quad
// facing away from most of the scene leaves those tiles nothing to walk.
TEST_F(LightTree, OrientedLightsAreBoundedByTheirCones) {
    // 160 x 90: tiles small enough that the quad's nodes are taken (their bound is the interval's,
    // which shrinks only like the tile's size over its distance).
    scene::Scene s = test_support::small_scene(160, 90);
    s.point_lights.clear();
    s.shading.ambient = glm::dvec3(0.0);
    scene::AreaLight quad;
    quad.center = {0.3, 2.6, -0.2};
    quad.u = {1.2, 0.0, 0.0};
    quad.v = {0.0, -0.2, 0.8};
    quad.normal = glm::normalize(glm::cross(quad.u, quad.v));
    quad.radiance = {2.0, 1.5, 1.0};
    quad.samples = 3000;
    scene::AreaLight ball;
    ball.shape = scene::AreaShape::sphere;
    ball.center = {1.6, 0.7, 1.4};
    ball.radius = 0.25;
    ball.radiance = {3.0, 3.0, 2.0};
    ball.samples = 2000;
    s.area_lights = {quad};
    for (int i = 0; i < 40; ++i) {  // single lights facing every way, behind the sphere
        const double a = std::sin(i * 12.9898) * 43758.5453, b = std::sin(i * 78.233) * 12345.678;
        const double u = a - std::floor(a), v = b - std::floor(b);
        const glm::dvec3 n(std::cos(6.283 * u) * std::sqrt(1 - (2 * v - 1) * (2 * v - 1)),
                           std::sin(6.283 * u) * std::sqrt(1 - (2 * v - 1) * (2 * v - 1)), 2 * v - 1);
        s.point_lights.push_back({{-3.0 + 6.0 * u, 1.2 + 0.6 * v, -3.0 + 0.8 * std::fmod(u + v, 1.0)},
                                  glm::dvec3(0.01),
                                  std::nullopt,
                                  false,
                                  n});
    }
    for (bool with_more : {false, true}) {
        // Then a sphere's samples, facing every way, and an isotropic light.
        if (with_more) s.point_lights.push_back({{-2.0, 2.5, 2.0}, {1.0, 1.0, 1.0}, std::nullopt});
        if (with_more) s.area_lights.push_back(ball);
        for (double error : {0.0, 0.05, 0.3}) {
            const render::Frame f = render_tree(s, error);
            const BoundCheck c = check_bound(f, s);
            std::printf(
                "oriented%s, E %.2f: cut %.1f (max %d), overflow %d of %d, every-light pixels %llu, max rel %.2e (bound "
                "%.2e)\n",
                with_more ? ", a sphere and isotropic" : "", error, f.stats.mean_lights_per_tile,
                f.stats.max_lights_per_tile, f.stats.overflow_tiles, f.stats.covered_tiles,
                static_cast<unsigned long long>(f.stats.all_lights_pixels), c.max_relative, c.max_reported);
            expect_bound_holds(c, error, std::string("oriented lights, E ") + std::to_string(error));
            if (error == 0.3 && !with_more) {
                EXPECT_LT(f.stats.overflow_tiles, f.stats.covered_tiles) << "the cones let nodes be taken";
                EXPECT_GT(c.max_reported, 0.0) << "some node stood for its lights";
            }
        }
    }
}

TEST_F(LightTree, AFewLightsAndParallelOnes) {
    // A cut of a few single lights, then the parallel lights: each entry counts (a cut one entry
    // short, or without the parallel lights, is far outside the bound).
    for (int count : {1, 3, 40}) {
        scene::Scene s = stress_scene(count, 10.0, 37, 23);
        s.directional_lights.push_back({glm::normalize(glm::dvec3(-1.0, -2.0, 0.5)), {0.4, 0.35, 0.3}});
        s.directional_lights.push_back({glm::normalize(glm::dvec3(1.0, -1.0, -0.5)), {0.1, 0.2, 0.3}});
        for (double error : {0.0, 0.2}) {
            const render::Frame f = render_tree(s, error);
            expect_bound_holds(check_bound(f, s), error,
                               std::to_string(count) + " lights and two parallel, E " + std::to_string(error));
            EXPECT_EQ(f.stats.overflow_tiles, 0);
        }
    }
}

// Per pixel, within N x 2^-24 of b plus `floor` (the same sum in another order).
double max_order_difference(const render::Frame& a, const render::Frame& b, int terms) {
    double worst = 0;
    for (size_t i = 0; i < a.color.size(); ++i) {
        const double allowed = terms * std::ldexp(1.0, -24) * std::abs(double(b.color[i])) + 1e-7;
        worst = std::max(worst, std::abs(double(a.color[i]) - double(b.color[i])) / allowed);
    }
    return worst;  // <= 1 holds
}

TEST_F(LightTree, ZeroErrorIsTheExactImageAndOverflowIsExact) {
    // E = 0 takes no node of two lights or more: the cut is the lights that reach the tile, summed
    // in tree order. Beyond CUT_CAPACITY lights every tile's cut overflows and takes every light.
    for (int count : {300, 2000}) {
        scene::Scene s = stress_scene(count, 10.0, 37, 23);
        const render::Frame naive = gpu().renderer->render(scene::prepare(s), {render::Method::deferred_naive});
        const render::Frame tree = render_tree(s, 0.0);
        EXPECT_LE(max_order_difference(tree, naive, count), 1.0) << count << " lights";
        if (count > CUT_CAPACITY) {
            // Every tile but those facing away from some lights (skipped, as exactly 0).
            EXPECT_GE(tree.stats.overflow_tiles, tree.stats.covered_tiles - 2);
        } else {
            EXPECT_EQ(tree.stats.overflow_tiles, 0);
            EXPECT_EQ(tree.stats.max_lights_per_tile, count) << "every light faces some tile from above";
        }
    }
}

TEST_F(LightTree, AFullPoolShadesTheTileWithEveryLight) {
    // With a parallel light, which a tile's cut adds after its nodes. Below OWN_CUT_MIN_LIGHTS a
    // tile that finds the pool full takes every light: exact, its bound 0.
    scene::Scene s = stress_scene(1000, 10.0, 37, 23);
    s.directional_lights.push_back({glm::normalize(glm::dvec3(-1.0, -2.0, 0.5)), {0.4, 0.35, 0.3}});
    const render::Frame tree = render_tree(s, 0.2, 2000);
    EXPECT_GT(tree.stats.overflow_tiles, 0) << "tiles that found the pool full";
    EXPECT_LT(tree.stats.overflow_tiles, tree.stats.covered_tiles) << "and tiles that took a cut";
    EXPECT_LE(tree.stats.pool_used, 2000u);
    expect_bound_holds(check_bound(tree, s), 0.2, "a full pool");
}

TEST_F(LightTree, TheTerminatorAndAChannelWithoutLightAreBounded) {
    // A tile's cut is chosen at its middle pixel; a pixel far dimmer (a sphere's terminator, no
    // ambient, lights from the side) must prove it too, or take every light. Lights of a colour
    // without blue, on a surface with and without it: a node's bound in a channel without light
    // is exactly 0 (with a rounding term of the other channels there, every node was refined to
    // single lights and every tile took every light). A fifth of the lights lie below the floor
    // (behind it: exactly 0).
    scene::Scene s = test_support::small_scene(64, 40);
    s.shading.ambient = {0.0, 0.0, 0.0};
    // Diffuse only: a glossy sphere's tiles (mirror directions spread wide) bound their specular
    // so loosely that their cuts do not fit, and they take every light.
    for (scene::Object& o : s.objects) o.material.specular = {0.0, 0.0, 0.0};
    s.objects[1].material.albedo = {0.8, 0.5, 0.0};
    s.point_lights.clear();
    for (int i = 0; i < 3000; ++i) {
        const double u = std::sin(i * 12.9898 + 1.0) * 43758.5453, v = std::sin(i * 78.233) * 12345.678;
        const double w = std::sin(i * 39.346) * 23421.631;
        const double a = u - std::floor(u), b = v - std::floor(v), c = w - std::floor(w);
        const glm::dvec3 ball = glm::dvec3(a - 0.5, b - 0.5, c - 0.5);
        const glm::dvec3 centre = i % 5 == 0 ? glm::dvec3(8.0, -1.0, 0.5) : glm::dvec3(8.0, 1.0, 0.5);
        s.point_lights.push_back({centre + ball, glm::dvec3(0.3 + a, 0.5 * b, 0.0) * (200.0 / 3000.0), std::nullopt});
    }
    for (double error : {0.05, 0.3}) {
        const render::Frame f = render_tree(s, error);
        const BoundCheck c = check_bound(f, s);
        std::printf(
            "terminator, E %.2f: cut %.1f, overflow %d, own-cut pixels %llu, every light %llu, max rel %.2e, "
            "bound %.2e\n",
            error, f.stats.mean_lights_per_tile, f.stats.overflow_tiles,
            static_cast<unsigned long long>(f.stats.own_cut_pixels),
            static_cast<unsigned long long>(f.stats.all_lights_pixels), c.max_relative, c.max_reported);
        expect_bound_holds(c, error, "terminator, E " + std::to_string(error));
        EXPECT_LT(f.stats.mean_lights_per_tile, 20.0) << "the far lights' nodes taken whole";
        EXPECT_LT(f.stats.overflow_tiles, f.stats.covered_tiles / 2) << "most tiles' cuts fit and hold";
    }
}

// Three lights on a vertical line above a diffuse floor, one 0.1 above their centroid and two
// 0.05 below it (a third moment that does not cancel), facing `normal` where given.
scene::Scene three_lights_in_a_line(std::optional<glm::dvec3> normal) {
    scene::Scene s = test_support::small_scene(48, 30);
    s.camera.position = {0.0, 4.0, 0.5};
    s.camera.target = {0.0, 0.0, 0.0};
    s.shading.ambient = {0.0, 0.0, 0.0};
    s.objects.resize(1);  // the floor alone, diffuse
    s.objects[0].material.specular = {0.0, 0.0, 0.0};
    s.point_lights = {{{0.0, 1.1, 0.0}, {1.0, 1.0, 1.0}, std::nullopt, false, normal},
                      {{0.001, 0.95, 0.0}, {1.0, 1.0, 1.0}, std::nullopt, false, normal},
                      {{-0.001, 0.95, 0.0}, {1.0, 1.0, 1.0}, std::nullopt, false, normal}};
    return s;
}

TEST_F(LightTree, TheRemainderBoundIsNearlyReachedAndHolds) {
    // Three lights on a vertical line above the floor, one 0.1 above their centroid and two 0.05
    // below it (a third moment that does not cancel): at the pixels below them the second-order
    // estimate of the diffuse light errs by nearly the third-order term, -(24 / 6) sum (p_i - c)^3
    // / r^5, about 0.4 of the remainder bound 4 T / r^5. A bound a few times too small shows as a
    // measured error beyond the reported one.
    const scene::Scene s = three_lights_in_a_line(std::nullopt);
    for (double error : {0.3, 1.0}) {
        const render::Frame f = render_tree(s, error);
        const BoundCheck c = check_bound(f, s);
        std::printf("three lights in a line, E %.1f: max rel %.3e, bound %.3e, measured / bound up to %.2f\n", error,
                    c.max_relative, c.max_reported, c.tightest);
        expect_bound_holds(c, error, "three lights, E " + std::to_string(error));
        EXPECT_GT(c.tightest, 0.2) << "the scene reaches its remainder bound closely";
    }
}

TEST_F(LightTree, ThePlanarEmittersRemainderBoundHolds) {
    // The three lights in a line, oriented down, as a planar emitter's samples are: the node's
    // estimate has the emitter's cosine in its kernel, and its remainder bound 44 T / r^5 (a bound
    // of the kernel's third derivative from the product rule, looser than the isotropic one).
    const scene::Scene s = three_lights_in_a_line(glm::dvec3(0.0, -1.0, 0.0));
    for (double error : {0.3, 1.0}) {
        const render::Frame f = render_tree(s, error);
        const BoundCheck c = check_bound(f, s);
        std::printf("three oriented lights in a line, E %.1f: max rel %.3e, bound %.3e, measured / bound up to %.3f\n",
                    error, c.max_relative, c.max_reported, c.tightest);
        expect_bound_holds(c, error, "three oriented lights, E " + std::to_string(error));
        EXPECT_GT(c.max_reported, 0.0) << "the node is taken as one estimate";
        // On the lights' axis the kernel's third derivative is 24 / r^5, 11 x below the bound's
        // 264 / r^5: measured 0.033 of the bound.
        EXPECT_GT(c.tightest, 0.02) << "the bound is no looser than the product rule makes it";
    }
}

TEST_F(LightTree, TheSpecularRemainderBoundIsNearlyReachedAndHolds) {
    // Two lights side by side, 0.02 apart, one unit from the floor along the mirrored view
    // direction of the image's middle pixel (a tile's middle), on a floor of Phong's specular
    // alone (m = 50, no diffuse, no ambient light): their node's estimate, the representative's
    // light, misses the lobe's curvature across the pair, about m / r^4 against the bound's
    // (6 s^m + m s^(m-1) (1 + 5 sin) + ...) / r^4 over the tile, so the error comes within a few
    // times of the specular remainder bound, and a bound ten times too small shows as a measured
    // error beyond the reported one.
    scene::Scene s = test_support::small_scene(40, 24);
    s.camera.position = {0.0, 4.0, 0.5};
    s.camera.target = {0.0, 0.0, 0.0};
    s.shading.ambient = {0.0, 0.0, 0.0};
    s.objects.resize(1);
    s.objects[0].material = {{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}, 50.0};
    const glm::dvec3 view = glm::normalize(s.camera.position), mirror = {-view.x, view.y, -view.z};
    s.point_lights.clear();
    for (double side : {-0.01, 0.01})
        s.point_lights.push_back({mirror + glm::dvec3(side, 0.0, 0.0), {1.0, 1.0, 1.0}, std::nullopt});
    for (double error : {0.3, 1.0}) {
        const render::Frame f = render_tree(s, error);
        const BoundCheck c = check_bound(f, s);
        std::printf("two lights in the lobe, E %.1f: max rel %.3e, bound %.3e, measured / bound up to %.2f, cut %.1f\n",
                    error, c.max_relative, c.max_reported, c.tightest, f.stats.mean_lights_per_tile);
        expect_bound_holds(c, error, "two lights in the lobe, E " + std::to_string(error));
        EXPECT_GT(c.tightest, 0.1) << "the scene reaches its specular remainder bound closely";
    }
}

// One dim light without a range, far off: the tree cuts (where every light has one it falls back
// to the culled lists, LightTree.EveryLightWithARangeFallsBackToTheCulledListsExactly).
void add_unlimited_light(scene::Scene& s) {
    s.point_lights.push_back({{40.0, 30.0, -40.0}, {1e-3, 1e-3, 1e-3}, std::nullopt});
}

TEST_F(LightTree, LightsWithARangeKeepTheirWindow) {
    // Lights with a range: a node whose lights all end before the tile is skipped, one that
    // reaches it is bounded with its lights' windows (judge_node). At E = 0 the cut is the lights
    // that reach the tile, exact up to the order of the sum.
    scene::Scene s = stress_scene(500, 10.0, 37, 23);
    for (size_t i = 0; i < s.point_lights.size(); ++i) s.point_lights[i].range = 1.0 + double(i % 5);
    add_unlimited_light(s);
    const render::Frame naive = gpu().renderer->render(scene::prepare(s), {render::Method::deferred_naive});
    const render::Frame exact = render_tree(s, 0.0);
    ASSERT_EQ(exact.tree_fallback, "") << "one light without a range: the tree cuts";
    EXPECT_LE(max_order_difference(exact, naive, 500), 1.0);
    EXPECT_LT(exact.stats.mean_lights_per_tile, 500.0) << "lights out of reach of a tile are skipped";
    expect_bound_holds(check_bound(render_tree(s, 0.5), s), 0.5, "every light with a range");
    // Half with a range, half without: the bound holds for the whole.
    for (size_t i = 0; i < s.point_lights.size(); i += 2) s.point_lights[i].range.reset();
    const render::Frame mixed = render_tree(s, 0.2);
    expect_bound_holds(check_bound(mixed, s), 0.2, "half with a range");
    // Twins of ranges 0.5 and 30 at each place: a node of them is taken as its representative with
    // the shortest range, which gives nothing beyond 0.5, and its bound spans what the longest
    // gives. Finer tiles (128x80) narrow each node's interval, so that a bound that forgets the
    // shortest range shows.
    s = stress_scene(500, 10.0, 128, 80);
    const size_t places = s.point_lights.size();
    for (size_t i = 0; i < places; ++i) {
        s.point_lights[i].range = 0.5;
        s.point_lights.push_back(s.point_lights[i]);
        s.point_lights.back().range = 30.0;
    }
    add_unlimited_light(s);
    for (double error : {0.2, 1.0}) {
        const render::Frame f = render_tree(s, error);
        ASSERT_EQ(f.tree_fallback, "");
        std::printf("twins of ranges 0.5 and 30, E %.1f: cut %.1f of %zu lights\n", error, f.stats.mean_lights_per_tile,
                    s.point_lights.size());
        expect_bound_holds(check_bound(f, s), error, "ranges of 0.5 and 30, E " + std::to_string(error));
    }
}

// A deferred-tree frame that fell back to `exact`'s method: its passes and image, bit for bit, a
// proven bound of 0 at every pixel, and the reason in the frame and in timings.json, with no cut.
void expect_exact_fallback(const render::Frame& tree, const render::Frame& exact) {
    EXPECT_EQ(tree.method, render::Method::deferred_tree);
    EXPECT_EQ(tree.shaded_as, exact.method);
    EXPECT_NE(tree.tree_fallback, "");
    EXPECT_TRUE(tree.color == exact.color);
    ASSERT_EQ(tree.error_bound.size(), size_t(tree.width) * size_t(tree.height));
    EXPECT_TRUE(std::all_of(tree.error_bound.begin(), tree.error_bound.end(), [](float b) { return b == 0.0f; }));
    std::vector<std::string> passes;
    for (const render::PassTime& p : tree.passes) passes.push_back(p.name);
    EXPECT_EQ(passes, render::pass_names(exact.method));
    const nlohmann::json timings = render::timings_report(tree, {}, 1.0, nullptr);
    EXPECT_EQ(timings["light_tree"]["fallback"], tree.tree_fallback);
    EXPECT_TRUE(timings["light_tree"]["tile_cut_mean"].is_null());
}

// Where every point light has a range, deferred-tree shades with deferred's passes: its image is
// deferred's bit for bit (the exact image of the ranged lights, up to the order of the sum), its
// proven bound 0 everywhere, its passes deferred's, and timings.json says so.
// Catches: the fall-back taken with a light of unlimited reach (its light would be culled by a
// range it does not have), the bound layer left empty or the tree's, the reason not reported.
TEST_F(LightTree, EveryLightWithARangeFallsBackToTheCulledListsExactly) {
    scene::Scene s = stress_scene(800, 10.0, 40, 24);
    for (size_t i = 0; i < s.point_lights.size(); ++i) s.point_lights[i].range = 0.8 + double(i % 7);
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame tree = render_tree(s, 0.3);
    const render::Frame deferred = gpu().renderer->render(prepared, {render::Method::deferred});
    const render::Frame naive = gpu().renderer->render(prepared, {render::Method::deferred_naive});
    expect_exact_fallback(tree, deferred);
    EXPECT_LE(max_order_difference(tree, naive, 800), 1.0);
    // One light without a range: the cut again.
    add_unlimited_light(s);
    EXPECT_EQ(render_tree(s, 0.3).tree_fallback, "");
}

// Below Scene::tree_min_lights point lights deferred-tree shades with deferred-naive's passes: its
// image is deferred-naive's bit for bit, its proven bound 0 everywhere, its passes naive's, and
// timings.json says why; with exactly that many lights it cuts.
// Catches: the fall-back taken at the threshold or not below it, an image other than every light's,
// the bound layer left empty, the reason not reported.
TEST_F(LightTree, FewerLightsThanTheThresholdShadeEveryLightExactly) {
    scene::Scene s = stress_scene(300, 10.0, 40, 24);
    s.tree_error = 0.3;
    s.tree_min_lights = 301;
    const scene::PreparedScene prepared = scene::prepare(s);
    const render::Frame tree = gpu().renderer->render(prepared, {render::Method::deferred_tree});
    const render::Frame naive = gpu().renderer->render(prepared, {render::Method::deferred_naive});
    expect_exact_fallback(tree, naive);
    EXPECT_NE(tree.tree_fallback.find("fewer than 301 point lights"), std::string::npos) << tree.tree_fallback;

    s.tree_min_lights = 300;
    const render::Frame cut = gpu().renderer->render(scene::prepare(s), {render::Method::deferred_tree});
    EXPECT_EQ(cut.shaded_as, render::Method::deferred_tree);
    EXPECT_EQ(cut.tree_fallback, "");
    EXPECT_GT(cut.stats.error_bound_max, 0.0) << "the cut took nodes for their lights";
}

// `count` lights in a slab, of three colours, every seventh with a range, moved by `shift` times a
// deterministic displacement of up to a unit.
std::vector<scene::PointLight> slab_lights(int count, double shift) {
    std::vector<scene::PointLight> lights;
    for (int i = 0; i < count; ++i) {
        const double u = std::sin(i * 12.9898) * 43758.5453, v = std::sin(i * 78.233) * 12345.6789;
        const glm::dvec3 p(20.0 * (u - std::floor(u)) - 10.0, 0.5 + 2.0 * (v - std::floor(v)), std::cos(i * 0.37) * 10.0);
        const glm::dvec3 move(std::sin(i * 1.3), std::cos(i * 2.1), std::sin(i * 0.7 + 1.0));
        lights.push_back({p + shift * move,
                          {1.0 + i % 3, 0.5 + 0.1 * (i % 5), 0.25},
                          i % 7 == 0 ? std::optional<double>(3.0 + i % 4) : std::nullopt});
    }
    return lights;
}

// The light tree as the GPU holds it after `g`'s light_tree_build pass (the refit) has run.
render::LightTreeNodes refitted_tree(const render::GpuScene& g) {
    const gpu::Context& ctx = *gpu().ctx;
    render::LightTreeRefitPass refit(ctx);
    gpu::CommandRunner runner(ctx);
    VkCommandBuffer cmd = runner.begin();
    gpu::hand_over(cmd, render::LightTreeRefitPass::uses(*g.tree));
    refit.record(cmd, *g.tree, g.lights);
    gpu::hand_over(cmd, {{}, {{&g.tree->buffer, gpu::use::host_read}}});
    runner.submit_and_wait();
    render::LightTreeNodes t;
    t.leaf_base = g.tree->leaf_base;
    t.lights = g.tree->lights;
    t.nodes.resize(2 * size_t(t.leaf_base));
    t.spreads.resize(t.leaf_base);
    void* mapped = nullptr;  // lavapipe's device memory is host-visible
    EXPECT_EQ(vkMapMemory(ctx.device, g.tree->buffer.memory, 0, VK_WHOLE_SIZE, 0, &mapped), VK_SUCCESS);
    if (!mapped) return t;
    const char* bytes = static_cast<const char*>(mapped);
    std::memcpy(t.nodes.data(), bytes, t.nodes.size() * sizeof(shared::GpuTreeNode));
    std::memcpy(t.spreads.data(), bytes + t.nodes.size() * sizeof(shared::GpuTreeNode),
                t.spreads.size() * sizeof(shared::GpuNodeSpread));
    vkUnmapMemory(ctx.device, g.tree->buffer.memory);
    return t;
}

// The tree refitted on the GPU to lights that moved holds, node by node, what its definition asks
// of the lights its leaves hold now (check_subtree: counts, boxes, summed colours, the
// representative in its box, the moments to float's rounding, ranges), over the topology the host
// built for where they were. Its third moments, moved up from nodes of 2^TREE_REFIT_DIRECT_HEIGHT
// leaves, bound the exact ones from above. Unmoved, the refit is the host's tree: the same boxes,
// counts and ranges, colours and representatives to float's rounding.
// Catches: a moment moved with the wrong sign or factor, a third moment that loses its bound, a
// leaf given another light, a range or a count lost on the way up, a level refitted before the one
// below it is written.
TEST_F(LightTree, RefitOnTheGpuHoldsTheMovedLightsNodeByNode) {
    if (!gpu().ctx->float64) GTEST_SKIP() << gpu().ctx->device_name() << " has no shaderFloat64";
    const int count = 5000;  // leaf_base 8192: three levels above TREE_REFIT_DIRECT_HEIGHT
    scene::Scene s = test_support::small_scene(16, 16);
    s.point_lights = slab_lights(count, 0.0);
    const glm::dvec3 origin = s.camera.position;
    render::GpuScene g =
        render::upload_scene(*gpu().ctx, std::make_shared<const scene::PreparedScene>(scene::prepare(s)), origin);
    render::add_light_tree(*gpu().ctx, g);
    ASSERT_TRUE(g.tree->refittable);
    const render::LightTreeNodes host = render::build_light_tree(g.scene().point_lights, origin);
    const uint32_t direct_top = host.leaf_base >> TREE_REFIT_DIRECT_HEIGHT;  // nodes below: summed over leaves

    // Unmoved: the host's tree.
    const render::GpuScene same = render::with_lights(*gpu().ctx, g, scene::prepare(s));
    ASSERT_TRUE(same.tree_refit);
    const render::LightTreeNodes unmoved = refitted_tree(same);
    for (uint32_t k = 1; k < 2 * host.leaf_base; ++k) {
        const shared::GpuTreeNode &a = host.nodes[k], &b = unmoved.nodes[k];
        ASSERT_EQ(a.hi_count.w, b.hi_count.w) << "node " << k;
        EXPECT_EQ(glm::vec3(a.lo_reach), glm::vec3(b.lo_reach)) << "node " << k;
        EXPECT_EQ(glm::vec3(a.hi_count), glm::vec3(b.hi_count)) << "node " << k;
        EXPECT_EQ(a.lo_reach.w, b.lo_reach.w) << "node " << k << ": reach";
        EXPECT_EQ(a.position_range.w, b.position_range.w) << "node " << k << ": range";
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(a.color_type[c], b.color_type[c], 1e-6 * a.color_type[c]) << "node " << k;
            EXPECT_NEAR(a.position_range[c], b.position_range[c], 1e-5 * (a.hi_count[c] - a.lo_reach[c]) + 1e-6)
                << "node " << k << ": representative";
        }
    }
    int depth = 0;
    EXPECT_EQ(check_subtree(unmoved, 1, 0, depth, direct_top), count);

    // Moved by up to a unit: every light in the leaf the host put it in, every node of the new places.
    s.point_lights = slab_lights(count, 1.0);
    const render::GpuScene moved = render::with_lights(*gpu().ctx, g, scene::prepare(s));
    const render::LightTreeNodes refit = refitted_tree(moved);
    EXPECT_EQ(check_subtree(refit, 1, 0, depth, direct_top), count);
    int leaves = 0;
    for (uint32_t j = 0; j < host.leaf_base; ++j) {
        const shared::GpuTreeNode& leaf = refit.nodes[host.leaf_base + j];
        EXPECT_EQ(leaf.hi_count.w, host.nodes[host.leaf_base + j].hi_count.w) << "leaf " << j;
        if (leaf.hi_count.w == 0) continue;
        ++leaves;
        const uint32_t light = host.leaf_lights[j];
        ASSERT_LT(light, uint32_t(count));
        EXPECT_EQ(glm::vec3(leaf.position_range), glm::vec3(s.point_lights[light].position - origin)) << "leaf " << j;
    }
    EXPECT_EQ(leaves, count);
    // How far above the exact third moment the moved-up bound lies, at the root (channel r).
    double exact_third = 0;
    const glm::dvec3 root(glm::vec3(refit.nodes[1].position_range));
    for (const scene::PointLight& l : s.point_lights)
        exact_third += glm::vec3(l.color).r * std::pow(glm::length(glm::dvec3(glm::vec3(l.position - origin)) - root), 3.0);
    std::printf("refit of %d moved lights: the root's third moment %.3f times its exact value\n", count,
                double(refit.spreads[1].third.r) / exact_third);
    EXPECT_GE(double(refit.spreads[1].third.r), exact_third * (1 - 1e-6));
}

// Where moving the third moment up is nearly tight: two halves of 1024 lights (each summed over its
// leaves), each 1023 dim lights at x = -+1 and one 3000 times as bright at x = -+0.001, so that each
// half's representative lies near the root's and its lights on one side of it. The root's bound
// must still hold (its first-order term, 3|e| tr S, is what keeps it above the exact value here).
TEST_F(LightTree, RefitThirdMomentHoldsWhereItsBoundIsNearlyTight) {
    if (!gpu().ctx->float64) GTEST_SKIP() << gpu().ctx->device_name() << " has no shaderFloat64";
    scene::Scene s = test_support::small_scene(8, 8);
    s.point_lights.clear();
    for (double side : {-1.0, 1.0})
        for (int i = 0; i < 1024; ++i)
            s.point_lights.push_back({glm::dvec3(i == 1023 ? side * 0.001 : side, 1.0, 0.0),
                                      glm::dvec3(i == 1023 ? 3000.0 : 1.0), std::nullopt});
    render::GpuScene g = render::upload_scene(*gpu().ctx, std::make_shared<const scene::PreparedScene>(scene::prepare(s)),
                                              s.camera.position);
    render::add_light_tree(*gpu().ctx, g);
    ASSERT_EQ(g.tree->leaf_base, 2048u);
    const render::LightTreeNodes refit = refitted_tree(render::with_lights(*gpu().ctx, g, scene::prepare(s)));
    int depth = 0;
    EXPECT_EQ(check_subtree(refit, 1, 0, depth, 2), 2048);  // the root's third moment: moved up, checked from below
}

// A moving scene's frames with the refitted tree: each within its proven bound of the exact image
// of its instant, and the light_tree_build pass timed in each.
TEST_F(LightTree, FramesOfMovingLightsWithTheRefittedTreeHoldTheirBound) {
    if (!gpu().ctx->float64) GTEST_SKIP() << gpu().ctx->device_name() << " has no shaderFloat64";
    scene::Scene s = stress_scene(3000, 20.0, 64, 40);  // leaf_base 4096: two levels moved up
    s.point_lights.clear();
    scene::LightGenerator g;
    g.count = 3000;
    g.bounds_min = {-8.0, 0.4, -8.0};
    g.bounds_max = {8.0, 2.5, 8.0};
    g.intensity_max = 0.05;
    g.motion = {scene::MotionKind::drift, 3.0};
    s.light_generators = {g};
    const std::vector<double> times = {0.0, 0.5, 1.5};
    const auto at = [&](double t) {
        scene::Scene moved = s;
        moved.time = t;
        moved.tree_error = 0.3;
        moved.tree_min_lights = 0;
        return scene::prepare(moved);
    };
    render::RenderOptions options{render::Method::deferred_tree, int(times.size()), true, 1};
    options.frame_scene = [&](int k) { return at(times[size_t(k)]); };
    const render::Frame f = gpu().renderer->render(at(times[0]), options);
    const bool timed = std::any_of(f.passes.begin(), f.passes.end(),
                                   [](const render::PassTime& p) { return p.name == "light_tree_build"; });
    EXPECT_TRUE(timed) << "the refit is a pass of the frame";
    EXPECT_EQ(f.light_tree_host_build.min_ms, f.light_tree_host_build.max_ms) << "the host built once, at upload";
    scene::Scene last = s;
    last.time = times.back();
    expect_bound_holds(check_bound(f, last), 0.3, "moving lights, the refitted tree");
}

TEST_F(LightTree, EveryTermAndSizeWithinTheBound) {
    // Fog, parallel lights, Blinn-Phong (also at m = 10000), polynomial attenuation and none;
    // odd sizes and one pixel.
    for (auto [width, height] : {std::pair{37, 23}, std::pair{1, 1}, std::pair{64, 40}}) {
        scene::Scene s = stress_scene(3000, 30.0, width, height);
        s.fog = {true, 2.0, 12.0, {0.3, 0.3, 0.35}};
        s.directional_lights.push_back({glm::normalize(glm::dvec3(-1.0, -2.0, 0.5)), {0.4, 0.35, 0.3}});
        const std::string size = std::to_string(width) + "x" + std::to_string(height);
        for (auto specular : {scene::SpecularModel::phong, scene::SpecularModel::blinn_phong}) {
            s.shading.specular = specular;
            const render::Frame f = render_tree(s, 0.1);
            expect_bound_holds(check_bound(f, s), 0.1,
                               size + (specular == scene::SpecularModel::phong ? " Phong" : " Blinn"));
        }
        scene::Scene glossy = s;
        for (scene::Object& o : glossy.objects) o.material.shininess = 10000.0;
        expect_bound_holds(check_bound(render_tree(glossy, 0.1), glossy), 0.1, size + " Blinn, m = 10000");
        s.attenuation = {scene::AttenuationModel::polynomial, 1.0, 0.5, 0.25, 0.0};
        s.tree_error = 0.1;
        expect_bound_holds(check_bound(render_tree(s, 0.1), s), 0.1, size + " polynomial");
        s.attenuation.model = scene::AttenuationModel::none;
        expect_bound_holds(check_bound(render_tree(s, 0.1), s), 0.1, size + " no attenuation");
    }
}

TEST_F(LightTree, AtTheLoopLimit) {
    // 65536 and 200000 lights: the walks and the lighting stay under llvmpipe's loop limit (a
    // dropped range would show as a dark image far outside the bound); from OWN_CUT_MIN_LIGHTS on,
    // a tile whose cut does not fit sends its pixels to cuts of their own.
    for (int count : {65536, 200000}) {
        scene::Scene s = stress_scene(count, 30.0, 32, 20);
        // A parallel light, which a pixel's own cut adds after its nodes.
        s.directional_lights.push_back({glm::normalize(glm::dvec3(-1.0, -2.0, 0.5)), {0.4, 0.35, 0.3}});
        const render::Frame f = render_tree(s, 0.2);
        const BoundCheck c = check_bound(f, s);
        std::printf(
            "%d lights: cut %.1f, overflow %d, own cuts %d (every light: %llu pixels), max rel %.2e, "
            "tree built in %.1f ms\n",
            count, f.stats.mean_lights_per_tile, f.stats.overflow_tiles, f.stats.own_cut_tiles,
            static_cast<unsigned long long>(f.stats.all_lights_pixels), c.max_relative, f.light_tree_host_build.median_ms);
        expect_bound_holds(c, 0.2, std::to_string(count) + " lights");
        static_assert(OWN_CUT_MIN_LIGHTS <= 65536);
        EXPECT_GT(f.stats.own_cut_pixels, 0u) << "pixels' own cuts over several light ranges";
    }
}

TEST_F(LightTree, TheSpreadOfANodesLightsLeavesNoBias) {
    // Lights over a floor, most of them far away, in a flat layer: the nodes the cut takes are
    // flat, and their centroids alone (without the second-order term of their spread, which
    // shade_cluster adds) would leave every pixel darker than the exact image.
    scene::Scene s = test_support::small_scene(64, 40);
    s.shading.ambient = {0.0, 0.0, 0.0};  // only the lights' light, so that their error is all there is
    s.point_lights.clear();
    for (int i = 0; i < 3000; ++i) {
        const double u = std::sin(i * 12.9898 + 1.0) * 43758.5453, v = std::sin(i * 78.233) * 12345.678;
        const double w = std::sin(i * 39.346) * 23421.631;
        const double a = u - std::floor(u), b = v - std::floor(v), c = w - std::floor(w);
        s.point_lights.push_back(
            {{(a - 0.5) * 40.0, 0.3 + 1.2 * c, (b - 0.5) * 40.0}, glm::dvec3(0.5 + a, 0.5 + b, 1.0) * 0.01, std::nullopt});
    }
    const double error = 0.5;
    const render::Frame f = render_tree(s, error);
    const BoundCheck c = check_bound(f, s);
    expect_bound_holds(c, error, "flat layer");
    std::printf("E %.1f: mean signed relative error %.2e over %d pixels, cut %.1f\n", error, c.mean_signed_relative,
                c.pixels, f.stats.mean_lights_per_tile);
    EXPECT_LT(std::abs(c.mean_signed_relative), 0.0018) << "the centroids' bias, which the spread's term removes";
}

TEST_F(LightTree, TheBoundHoldsAcrossSilhouettes) {
    // A tile's cut is chosen at its middle pixel. In a tile across a silhouette that pixel lies on
    // a sphere, near lights that face it, and the rest on the floor behind, or the other way
    // round: each node's bound holds at every pixel of the tile, and each pixel proves the sum.
    scene::Scene s = scene::load_scene_file(std::string(SHADELAB_SOURCE_DIR) + "/assets/many_lights.json");
    s.width = 320;
    s.height = 180;
    s.attenuation.cutoff = 0;
    scene::replace_lights(s, 1024);
    for (double error : {0.05, 0.3}) {
        const render::Frame f = render_tree(s, error);
        const BoundCheck c = check_bound(f, s);
        std::printf("many_lights 320x180, 1024 lights, E %.2f: max rel %.3f, mean signed %.2e, rmse/peak %.3e, cut %.1f\n",
                    error, c.max_relative, c.mean_signed_relative, c.rmse_over_peak, f.stats.mean_lights_per_tile);
        expect_bound_holds(c, error, "many_lights, E " + std::to_string(error));
    }
}

TEST_F(LightTree, SeamsAndPoppingStayWithinTheBound) {
    // Neighbouring tiles take different cuts (seams), and a moving camera changes the cuts
    // (popping). Both are changes of the error, which each frame bounds: the error's jump across a
    // tile border, and its change from one frame to the next, stay within E x (exact + exact').
    const double error = 0.2;
    scene::Scene s = stress_scene(3000, 30.0, 64, 40);
    const glm::dvec3 target = s.camera.target, offset = s.camera.position - s.camera.target;
    std::vector<double> previous_error, previous_exact;
    double worst_seam = 0, worst_pop = 0, seam_jump = 0, inner_jump = 0, pop = 0, peak = 0;
    for (int k = 0; k < 6; ++k) {
        const double a = k * 2.0 * 3.14159265358979 / 180.0;
        s.camera.position = target + glm::dvec3(std::cos(a) * offset.x + std::sin(a) * offset.z, offset.y,
                                                -std::sin(a) * offset.x + std::cos(a) * offset.z);
        const render::Frame tree = render_tree(s, error);
        const render::Frame naive = gpu().renderer->render(scene::prepare(s), {render::Method::deferred_naive});
        std::vector<double> err(tree.color.size()), exact(tree.color.size());
        for (size_t i = 0; i < err.size(); ++i) {
            err[i] = double(tree.color[i]) - double(naive.color[i]);
            exact[i] = naive.color[i];
            if (i % 4 != 3) peak = std::max(peak, exact[i]);
        }
        const double tolerance = 1e-5;  // the float sums' order, well above their rounding here
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x + 1 < s.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const size_t i = 4 * (size_t(y) * s.width + x) + c, j = i + 4;
                    if (naive.color[i - c + 3] == 0 || naive.color[j - c + 3] == 0) continue;
                    const double jump = std::abs(err[i] - err[j]);
                    const bool border = (x + 1) % TILE_SIZE == 0;
                    (border ? seam_jump : inner_jump) = std::max(border ? seam_jump : inner_jump, jump);
                    worst_seam = std::max(worst_seam, jump - error * (exact[i] + exact[j]) - tolerance);
                }
        if (!previous_error.empty())
            for (size_t i = 0; i < err.size(); ++i) {
                if (i % 4 == 3 || naive.color[i - i % 4 + 3] == 0) continue;
                const double change = std::abs(err[i] - previous_error[i]);
                pop = std::max(pop, change);
                worst_pop = std::max(worst_pop, change - error * (exact[i] + previous_exact[i]) - tolerance);
            }
        previous_error = err;
        previous_exact = exact;
    }
    std::printf("E %.2f: error jump across tile borders %.2e, inside tiles %.2e, frame to frame %.2e (of peak %.3f)\n",
                error, seam_jump, inner_jump, pop, peak);
    EXPECT_LE(worst_seam, 0.0);
    EXPECT_LE(worst_pop, 0.0);
}

}  // namespace
