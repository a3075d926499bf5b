#include "bench/compare.h"

#include <cmath>
#include <map>

namespace bench {
namespace {

double median_of(const nlohmann::json& row, const char* key) {
    const auto& v = row.value(key, nlohmann::json(nullptr));
    return v.is_object() ? v.value("median", NAN) : NAN;
}

double rmse_of(const nlohmann::json& row) { return row["rmse"].is_number() ? row["rmse"].get<double>() : NAN; }

}  // namespace

Comparison compare_results(const nlohmann::json& a, const nlohmann::json& b) {
    Comparison c;
    c.a_commit = a["machine"]["commit"].get<std::string>(), c.a_device = a["machine"]["device"].get<std::string>();
    c.b_commit = b["machine"]["commit"].get<std::string>(), c.b_device = b["machine"]["device"].get<std::string>();
    c.a_rows = a["configurations"].size(), c.b_rows = b["configurations"].size();
    std::map<std::string, const nlohmann::json*> by_id;
    for (const auto& row : a["configurations"]) by_id[row["id"].get<std::string>()] = &row;
    for (const auto& row : b["configurations"]) {
        const auto it = by_id.find(row["id"].get<std::string>());
        if (it == by_id.end()) continue;
        c.rows.push_back({it->first, median_of(*it->second, "total_ms"), median_of(row, "total_ms"), rmse_of(*it->second),
                          rmse_of(row)});
    }
    return c;
}

}  // namespace bench
