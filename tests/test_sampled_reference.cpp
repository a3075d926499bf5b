// render --check-pixels (render/sampled_reference): the exact image on sampled pixels, for light
// counts whose exact image everywhere would take too long. The lattice of pixels, and the check
// against the CPU model on a real deferred-tree render: it finds no pixel beyond the proven bound
// where there is none, and finds the one a changed pixel puts there.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "gpu_test_support.h"
#include "render/sampled_reference.h"
#include "scene/lights.h"

namespace {

using test_support::gpu;

// Catches: fewer or more pixels than asked, repeats, pixels outside the image, or a lattice
// bunched in one part of it.
TEST(SampledReference, TheLatticeSpreadsKDistinctPixelsOverTheImage) {
    for (const auto& [w, h, k] : {std::tuple{640, 360, 4096}, {97, 13, 50}, {1, 1, 10}, {8, 8, 64}, {300, 200, 1}}) {
        const std::vector<size_t> p = render::sample_pixels(w, h, k);
        const size_t want = std::min(size_t(w) * h, size_t(k));
        EXPECT_EQ(p.size(), want) << w << "x" << h << ", k " << k;
        EXPECT_EQ(std::set<size_t>(p.begin(), p.end()).size(), p.size()) << "repeats";
        int left = 0, top = 0;
        for (size_t i : p) {
            EXPECT_LT(i, size_t(w) * h);
            left += int(i % w) < w / 2 ? 1 : 0;
            top += int(i / w) < h / 2 ? 1 : 0;
        }
        if (want >= 50) {
            EXPECT_NEAR(double(left) / double(want), 0.5, 0.15) << "left half";
            EXPECT_NEAR(double(top) / double(want), 0.5, 0.2) << "top half";
        }
    }
    EXPECT_TRUE(render::sample_pixels(16, 16, 0).empty());
}

class SampledCheck : public test_support::GpuTest {};

// Catches: a check that cannot fail (a pixel 30% off not counted beyond its bound), or one that
// compares the wrong pixels (a real render then fails it).
TEST_F(SampledCheck, FindsNoPixelBeyondTheBoundAndTheOneMadeSo) {
    scene::Scene s = test_support::small_scene(64, 40);
    s.attenuation.cutoff = 0.0;
    scene::replace_lights(s, 800);
    s.tree_error = 0.1;
    s.tree_min_lights = 0;  // the cut, not every light
    scene::Scene unlimited = s;
    const scene::PreparedScene prepared = scene::prepare(std::move(s));
    const scene::PreparedScene exact = scene::prepare(std::move(unlimited));
    render::Frame f = gpu().renderer->render(prepared, {render::Method::deferred_tree});
    const render::SampledCheck c = render::check_sampled_pixels(f, exact.scene(), 500);
    std::printf("%d of %d pixels compared: max relative %.2e, mean %.2e, bound max %.3f, %d beyond\n", c.compared,
                c.requested, c.max_relative, c.mean_relative, c.max_bound, c.over_bound);
    EXPECT_EQ(c.requested, 500);
    EXPECT_GT(c.compared, 200);
    EXPECT_EQ(c.over_bound, 0);
    EXPECT_LE(c.max_relative, 0.1);
    EXPECT_LE(c.max_bound, 0.1);

    // One sampled, covered pixel 30% too bright: beyond any bound of at most E = 0.1.
    const std::vector<size_t> pixels = render::sample_pixels(f.width, f.height, 500);
    const auto covered = std::find_if(pixels.begin(), pixels.end(), [&](size_t i) { return f.color[4 * i + 3] != 0; });
    ASSERT_NE(covered, pixels.end());
    for (int ch = 0; ch < 3; ++ch) f.color[4 * *covered + ch] *= 1.3f;
    const render::SampledCheck changed = render::check_sampled_pixels(f, exact.scene(), 500);
    EXPECT_EQ(changed.over_bound, 1);
    EXPECT_GT(changed.max_relative, 0.25);
}

}  // namespace
