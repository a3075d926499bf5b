// The CPU model runs per pixel and per light: spread image rows over every hardware thread.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace model {

// Calls row(y) for every y in [0, height), rows interleaved over the threads (cost varies by row).
template <class RowFn>
void for_each_row(int height, const RowFn& row) {
    const auto rows = [&](int first, int step) {
        for (int y = first; y < height; y += step) row(y);
    };
    const int threads = int(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
    std::vector<std::jthread> workers;
    for (int t = 1; t < threads; ++t) workers.emplace_back(rows, t, threads);
    rows(0, threads);
}

}  // namespace model
