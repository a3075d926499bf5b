// The bench's result row, once: the fields of a configuration object in results.json and the
// columns of results.csv both come from this table, and results.json carries the CSV's columns
// ("csv_columns") so that tools/report.py never keeps its own copy.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

// What a CSV column holds of its field: the value, or one statistic of a pass-time object.
enum class Cell { value, median, min, max };

// What a field may hold, as results.json's reader (bench/results_file.h) checks it. Every kind
// but text, whole and image may also be null (not run, not applicable, NaN written as null).
enum class Kind {
    text,           // a non-empty string
    optional_text,  // a string or null
    whole,          // an integer >= 0
    count,          // an integer >= 0, or null
    number,         // a finite number, or null
    pass_times,     // {"median", "min", "max"} in ms, each a number or null; or null
    image,          // a path inside the folder's images/: "images/NAME" (bench/results_file.h)
};

struct Column {
    std::string name;   // the CSV column
    std::string field;  // the configuration object's key
    Cell cell;
    Kind kind;
};

const std::vector<Column>& result_columns();
std::vector<std::string> csv_columns();

// Throws std::logic_error naming the first field the table has and the row lacks, or the other
// way round: a row that drifted from the table is a bug, not a file to write.
void check_row(const nlohmann::json& row);

// The whole results.csv: the header and one line per row, cells quoted as in RFC 4180 where needed.
std::string results_csv(const nlohmann::json& rows);

}  // namespace bench
