// The bench's one column table: results.csv and results.json's rows cannot drift apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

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

// A row as results.json holds it: every field of the table, each of the kind the table gives it,
// and nothing else; empty optionals and non-finite numbers as null.
TEST(ResultColumns, ARowIsWrittenWithExactlyTheTablesFieldsOfTheirKinds) {
    bench::Row r;
    r.id = "default/deferred-l16-t8-c0";
    r.scene = "default";
    r.method = "deferred";
    r.index = 7;
    r.lights = 16;
    r.rmse = 0.25;
    r.psnr_db = INFINITY;  // equal images
    r.tile_seams = 3;
    r.lighting_ms = bench::PassTimes{1.5, 1.0, 2.0};
    r.image = {"images/a.png"}, r.error_map = {"images/b.png"}, r.truth_image = {"images/c.png"};
    const nlohmann::json row = bench::row_json(r);
    std::set<std::string> fields;
    for (const bench::Column& c : bench::result_columns()) {
        fields.insert(c.field);
        ASSERT_TRUE(row.contains(c.field)) << c.field;
        const nlohmann::json& v = row[c.field];
        switch (c.kind) {
            case bench::Kind::text: EXPECT_TRUE(v.is_string() && !v.get<std::string>().empty()) << c.field; break;
            case bench::Kind::optional_text: EXPECT_TRUE(v.is_null() || v.is_string()) << c.field; break;
            case bench::Kind::whole: EXPECT_TRUE(v.is_number_integer()) << c.field; break;
            case bench::Kind::count: EXPECT_TRUE(v.is_null() || v.is_number_integer()) << c.field; break;
            case bench::Kind::number: EXPECT_TRUE(v.is_null() || v.is_number()) << c.field; break;
            case bench::Kind::pass_times: EXPECT_TRUE(v.is_null() || v.is_object()) << c.field; break;
            case bench::Kind::image: EXPECT_TRUE(v.is_string()) << c.field; break;
        }
    }
    EXPECT_EQ(row.size(), fields.size());
    EXPECT_EQ(row["id"], r.id);
    EXPECT_EQ(row["index"], 7);
    EXPECT_EQ(row["lights"], 16);
    EXPECT_EQ(row["rmse"], 0.25);
    EXPECT_TRUE(row["psnr_db"].is_null());
    EXPECT_EQ(row["tile_seams"], 3);
    EXPECT_TRUE(row["flicker_pixels"].is_null());
    EXPECT_EQ(row["lighting_ms"], nlohmann::json({{"median", 1.5}, {"min", 1.0}, {"max", 2.0}}));
    EXPECT_TRUE(row["culling_ms"].is_null());
    EXPECT_EQ(row["truth_image"], "images/c.png");
    // The CSV's cells of the same row: the lighting pass's median, total_ms and its min and max.
    const std::string csv = bench::results_csv(nlohmann::json::array({row}));
    EXPECT_NE(csv.find(",1.5,"), std::string::npos) << csv;
    EXPECT_NE(csv.find(",0.0,0.0,0.0,"), std::string::npos) << csv;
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
