// `shadelab bench --compare A B`: two results.json files side by side, each configuration both
// hold, B's time against A's.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

struct ComparedRow {
    std::string id;
    double a_total_ms = 0, b_total_ms = 0;  // the median frame; NaN where a file has none
    double a_rmse = 0, b_rmse = 0;          // NaN where a file has none
};

struct Comparison {
    std::vector<ComparedRow> rows;  // in B's order
    std::string a_commit, a_device, b_commit, b_device;
    size_t a_rows = 0, b_rows = 0;
};

// The configurations of `b` whose id `a` holds too, matched by id. Both are results.json as
// bench/results_file.h reads them (checked: every row an id, the machine's commit and device).
Comparison compare_results(const nlohmann::json& a, const nlohmann::json& b);

}  // namespace bench
