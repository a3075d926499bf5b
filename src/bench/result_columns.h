// The bench's result row, once: a typed row (Row), and the table of its columns from which both a
// configuration object of results.json and a line of results.csv are made. results.json carries
// the CSV's columns ("csv_columns") so that tools/report.py never keeps its own copy.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace bench {

// A pass's GPU time over the measured frames, in ms.
struct PassTimes {
    double median = 0, min = 0, max = 0;
};

// A file of the results folder: "images/NAME" (bench/results_file.h checks it on reading).
struct ImagePath {
    std::string path;
};

// One configuration's measurements; docs/bench-results.md says what each field means. An empty
// optional is null in results.json and an empty cell in results.csv: not run, not applicable
// (a pass the method does not have, a comparison its scene has no exact image for), or set later
// (ceiling_fraction by bench/sweep.h, the FLIP columns by tools/report.py).
struct Row {
    std::string id;
    std::size_t index = 0;
    std::string scene, method;
    int lights = 0, tessellation = 0;
    double cutoff = 0;
    std::optional<double> tree_error;
    std::optional<std::string> gbuffer_precision;
    // deferred-tree: "cut", or where it fell back (render/tree_fallback.h) "culled-lists" (deferred's
    // passes) or "every-light" (deferred-naive's)
    std::optional<std::string> tree_shading;
    double offset = 0;
    int gbuffer_bytes_per_pixel = 0;
    int width = 0, height = 0;
    std::optional<PassTimes> gbuffer_ms, culling_ms, light_cut_ms;
    std::optional<PassTimes> light_tree_build_ms;  // the GPU's refit of the tree (a pass)
    std::optional<double> light_tree_host_ms;      // the host's build
    std::optional<PassTimes> lighting_ms, forward_ms;
    PassTimes total_ms;
    double wall_ms = 0, exposure = 0, rmse = 0;
    std::optional<double> rmse_vs_exact, max_vs_exact, max_relative_vs_exact;
    std::optional<int> tile_seams;
    std::optional<double> tile_seam_max;
    std::optional<int> flicker_pixels, flicker_stable_pixels;
    std::optional<double> flicker_max;
    std::optional<double> error_bound_max, error_bound_mean;
    double max_abs_error = 0, psnr_db = 0;  // psnr_db: infinite where the images are equal (null)
    int non_finite = 0;
    std::optional<double> gbuffer_max_error;
    std::uint64_t evaluations = 0, in_range = 0;
    std::optional<double> culling_efficiency, evaluations_per_s, ceiling_fraction;
    double mean_lights_per_tile = 0;
    int coarse_list_tiles = 0, overflow_tiles = 0, own_cut_tiles = 0;
    std::uint64_t all_lights_pixels = 0;
    int lights_below_cutoff = 0;
    ImagePath image, error_map, truth_image;
    std::optional<double> flip_mean, flip_p99;
};

// What a CSV column holds of its field: the value, or one statistic of a pass-time object.
enum class Cell { value, median, min, max };

// What a field may hold, as results.json's reader (bench/results_file.h) checks it; it follows
// from the Row member's type. A non-finite number is written as null.
enum class Kind {
    text,           // a non-empty string: std::string
    optional_text,  // a string or null: std::optional<std::string>
    whole,          // an integer >= 0: an integer
    count,          // an integer >= 0, or null: an optional integer
    number,         // a finite number, or null: double, std::optional<double>
    pass_times,     // {"median", "min", "max"} in ms, each a number or null; or null: PassTimes
    image,          // a path inside the folder's images/: ImagePath
};

struct Column {
    std::string name;   // the CSV column
    std::string field;  // the configuration object's key
    Cell cell;
    Kind kind;
    std::function<nlohmann::json(const Row&)> value;  // the field's JSON value in a row
};

const std::vector<Column>& result_columns();
std::vector<std::string> csv_columns();

// A configuration object of results.json: every field of the table, nothing else.
nlohmann::json row_json(const Row& row);

// The whole results.csv: the header and one line per row, cells quoted as in RFC 4180 where needed.
std::string results_csv(const nlohmann::json& rows);

}  // namespace bench
