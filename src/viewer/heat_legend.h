// The colour bar of each heat map view (presenter.h's views, present.comp's scales): what the
// colour measures, the labels along the bar, and why a map is one colour where the tile
// statistics say it is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shared.h"

namespace viewer {

struct HeatLegend {
    std::string what;
    std::vector<std::pair<float, std::string>> ticks;  // position along the bar (0 to 1), label
    std::string note;
};

// None for a view that is no heat map. `stats`: the frame's `tiles` tile statistics (may be null
// for the difference and error-bound views, which do not read them). `bounded`: the method proves
// a per-pixel bound (deferred-tree), in whose units the difference view then shows the error.
std::optional<HeatLegend> heat_legend(int view, uint32_t lights, bool bounded, const shared::TileStats* stats,
                                      size_t tiles);

}  // namespace viewer
