// The heat maps' colour bars: their labels follow present.comp's scales, and a map that is one
// colour says why, from the tile statistics.
#include <gtest/gtest.h>

#include <vector>

#include "viewer/heat_legend.h"

namespace {

shared::TileStats tile(uint32_t evaluated, uint32_t in_range, uint32_t covered) {
    shared::TileStats s{};
    s.counts = glm::uvec4(evaluated, in_range, covered, 0u);
    return s;
}

TEST(HeatLegend, OnlyTheHeatMapViewsHaveOne) {
    for (int view : {VIEW_LIT, VIEW_POSITION, VIEW_NORMAL, VIEW_ALBEDO, VIEW_SPECULAR, VIEW_SHININESS})
        EXPECT_FALSE(viewer::heat_legend(view, 16, false, nullptr, 0)) << view;
    for (int view : {VIEW_EVALUATIONS, VIEW_EFFICIENCY, VIEW_DIFFERENCE, VIEW_ERROR_BOUND})
        EXPECT_TRUE(viewer::heat_legend(view, 16, false, nullptr, 0)) << view;
}

TEST(HeatLegend, LabelsFollowTheShadersScales) {
    // Evaluations: 0 to the light count (present.comp's heat_top), linear.
    const auto e = viewer::heat_legend(VIEW_EVALUATIONS, 4096, false, nullptr, 0);
    ASSERT_EQ(e->ticks.size(), 3u);
    EXPECT_EQ(e->ticks[1], std::make_pair(0.5f, std::string("2048")));
    EXPECT_EQ(e->ticks[2], std::make_pair(1.0f, std::string("4096")));
    // The difference: log10 from -6 to 0, so 1e-4 a third of the way; the bound: -4 to 0.
    const auto d = viewer::heat_legend(VIEW_DIFFERENCE, 16, false, nullptr, 0);
    EXPECT_FLOAT_EQ(d->ticks[1].first, (-4.0f + 6.0f) / 6.0f);
    EXPECT_EQ(d->ticks[1].second, "1e-4");
    const auto b = viewer::heat_legend(VIEW_ERROR_BOUND, 16, false, nullptr, 0);
    EXPECT_FLOAT_EQ(b->ticks[2].first, (-2.0f + 4.0f) / 4.0f);
    EXPECT_EQ(b->ticks[2].second, "1e-2");
    for (const auto& legend : {e, d, b})
        for (const auto& [t, label] : legend->ticks) {
            EXPECT_GE(t, 0.0f);
            EXPECT_LE(t, 1.0f);
        }
}

// With a per-pixel bound (deferred-tree) the difference view is in the bound's units, linear: its
// bar says so, and what is beyond the bound.
TEST(HeatLegend, TheDifferenceInTheBoundsUnitsWhereThereIsOne) {
    const auto plain = viewer::heat_legend(VIEW_DIFFERENCE, 16, false, nullptr, 0);
    const auto bounded = viewer::heat_legend(VIEW_DIFFERENCE, 16, true, nullptr, 0);
    EXPECT_NE(plain->what, bounded->what);
    EXPECT_NE(bounded->what.find("bound allows"), std::string::npos);
    EXPECT_EQ(bounded->ticks.front(), std::make_pair(0.0f, std::string("0")));
    EXPECT_EQ(bounded->ticks.back().first, 1.0f);
    EXPECT_NE(bounded->note.find("white: beyond it"), std::string::npos);
    // The other views do not change with it.
    EXPECT_EQ(viewer::heat_legend(VIEW_ERROR_BOUND, 16, true, nullptr, 0)->what,
              viewer::heat_legend(VIEW_ERROR_BOUND, 16, false, nullptr, 0)->what);
}

TEST(HeatLegend, AOneColourMapSaysWhy) {
    // Every covered tile evaluates all 64 lights at each pixel (cutoff 0): one colour, said so; a
    // tile without surface does not count.
    std::vector<shared::TileStats> all{tile(64 * 10, 64 * 10, 10), tile(64 * 3, 64 * 3, 3), tile(0, 0, 0)};
    EXPECT_NE(viewer::heat_legend(VIEW_EVALUATIONS, 64, false, all.data(), all.size())->note.find("every light"),
              std::string::npos);
    EXPECT_NE(viewer::heat_legend(VIEW_EFFICIENCY, 64, false, all.data(), all.size())->note.find("every evaluation"),
              std::string::npos);
    // Tiles that differ: no note.
    std::vector<shared::TileStats> culled{tile(20, 10, 10), tile(60, 15, 3)};
    EXPECT_EQ(viewer::heat_legend(VIEW_EVALUATIONS, 64, false, culled.data(), culled.size())->note, "");
    EXPECT_EQ(viewer::heat_legend(VIEW_EFFICIENCY, 64, false, culled.data(), culled.size())->note, "");
    // The same share everywhere, below every light: said with the number.
    std::vector<shared::TileStats> half{tile(20, 10, 10), tile(6, 3, 3)};
    EXPECT_NE(viewer::heat_legend(VIEW_EVALUATIONS, 64, false, half.data(), half.size())->note.find("2.0 lights"),
              std::string::npos);
    EXPECT_NE(viewer::heat_legend(VIEW_EFFICIENCY, 64, false, half.data(), half.size())->note.find("50%"),
              std::string::npos);
    // No surface at all.
    std::vector<shared::TileStats> empty{tile(0, 0, 0)};
    EXPECT_NE(viewer::heat_legend(VIEW_EVALUATIONS, 64, false, empty.data(), empty.size())->note.find("no tile"),
              std::string::npos);
}

}  // namespace
