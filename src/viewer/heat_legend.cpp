#include "viewer/heat_legend.h"

#include <algorithm>
#include <cstdio>

namespace viewer {
namespace {

std::string number(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%g", v);
    return s;
}

// Why a per-tile map is one colour: every covered tile's value the same.
std::string uniform_note(int view, uint32_t lights, const shared::TileStats* stats, size_t tiles) {
    double lo = 0, hi = 0;
    bool any = false;
    for (size_t i = 0; stats && i < tiles; ++i) {
        const shared::TileStats& s = stats[i];
        if (s.counts.z == 0) continue;
        const double v = view == VIEW_EVALUATIONS ? double(s.counts.x) / double(s.counts.z)
                                                  : double(s.counts.y) / double(std::max(s.counts.x, 1u));
        lo = any ? std::min(lo, v) : v;
        hi = any ? std::max(hi, v) : v;
        any = true;
    }
    if (!any) return "no tile has a surface: nothing to show";
    if (hi - lo > 1e-9 * std::max(hi, 1.0)) return "";
    char note[160];
    if (view == VIEW_EVALUATIONS && hi == double(lights))
        return "one colour: every tile evaluates every light at each pixel (no light is culled)";
    if (view == VIEW_EVALUATIONS)
        std::snprintf(note, sizeof note, "one colour: every tile evaluates %.1f lights at each pixel", hi);
    else if (hi == 1.0)
        return "one colour: every evaluation is in range (each light evaluated reaches its pixel)";
    else
        std::snprintf(note, sizeof note, "one colour: %.0f%% of the evaluations in range in every tile", 100.0 * hi);
    return note;
}

}  // namespace

std::optional<HeatLegend> heat_legend(int view, uint32_t lights, bool bounded, const shared::TileStats* stats,
                                      size_t tiles) {
    HeatLegend l;
    const double top = std::max(lights, 1u);
    switch (view) {
        case VIEW_EVALUATIONS:
            l.what = "light evaluations per covered pixel, per tile";
            l.ticks = {{0.0f, "0"}, {0.5f, number(top / 2)}, {1.0f, number(top)}};
            l.note = uniform_note(view, lights, stats, tiles);
            return l;
        case VIEW_EFFICIENCY:
            l.what = "evaluations in range, per tile";
            l.ticks = {{0.0f, "0%"}, {0.5f, "50%"}, {1.0f, "100%"}};
            l.note = uniform_note(view, lights, stats, tiles);
            return l;
        case VIEW_DIFFERENCE:
            if (bounded) {  // linear, in the bound's units (present.comp)
                l.what = "|this - deferred-naive| / what the pixel's bound allows";
                l.ticks = {{0.0f, "0"}, {0.5f, "half"}, {1.0f, "all of it"}};
                l.note = "the bound plus two float sums' rounding, times the exact value; white: beyond it";
                return l;
            }
            // log10 from -6 to 0
            l.what = "|this - deferred-naive| / mid grey";
            l.ticks = {{0.0f, "<=1e-6"}, {1.0f / 3, "1e-4"}, {2.0f / 3, "1e-2"}, {1.0f, "1"}};
            l.note = "black: no surface; magenta: NaN or infinite";
            return l;
        case VIEW_ERROR_BOUND:  // log10 from -4 to 0
            l.what = "proven bound of |tree - exact| / exact";
            l.ticks = {{0.0f, "<=1e-4"}, {0.25f, "1e-3"}, {0.5f, "1e-2"}, {0.75f, "0.1"}, {1.0f, "1"}};
            l.note = "black: no surface; magenta: NaN or infinite";
            return l;
        default: return std::nullopt;
    }
}

}  // namespace viewer
