// The bench's one column table: results.csv and results.json's rows cannot drift apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <stdexcept>

#include "bench/result_columns.h"

namespace {

nlohmann::json full_row() {
    nlohmann::json row = nlohmann::json::object();
    for (const bench::Column& c : bench::result_columns()) row[c.field] = nullptr;
    return row;
}

TEST(ResultColumns, NamesAreUniqueAndEveryFieldIsAColumn) {
    std::set<std::string> names;
    for (const std::string& n : bench::csv_columns()) EXPECT_TRUE(names.insert(n).second) << n;
    EXPECT_EQ(bench::csv_columns().front(), "id");
    EXPECT_EQ(bench::csv_columns().back(), "flip_p99");
}

TEST(ResultColumns, ARowThatDriftedFromTheTableIsRefused) {
    nlohmann::json row = full_row();
    EXPECT_NO_THROW(bench::check_row(row));
    row["not_a_column"] = 1;
    EXPECT_THROW(bench::check_row(row), std::logic_error);
    row = full_row();
    row.erase("scene");
    EXPECT_THROW(bench::check_row(row), std::logic_error);
}

TEST(ResultColumns, PassTimesFlattenAndCellsAreQuoted) {
    nlohmann::json row = full_row();
    row["id"] = "a,b";
    row["total_ms"] = {{"median", 2.5}, {"min", 2.0}, {"max", 3.0}};
    row["lighting_ms"] = {{"median", 1.5}, {"min", 1.0}, {"max", 2.0}};
    row["method"] = "say \"hi\"";
    const std::string csv = bench::results_csv(nlohmann::json::array({row}));
    const std::string line = csv.substr(csv.find('\n') + 1);
    EXPECT_EQ(line.rfind("\"a,b\",", 0), 0u) << line;
    EXPECT_NE(line.find("\"say \"\"hi\"\"\""), std::string::npos) << line;
    EXPECT_NE(line.find(",1.5,"), std::string::npos) << line;          // lighting_ms: the median
    EXPECT_NE(line.find(",2.5,2.0,3.0,"), std::string::npos) << line;  // total_ms, its min and max
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), long(bench::csv_columns().size()) - 1 + 1);  // one comma quoted
}

}  // namespace
