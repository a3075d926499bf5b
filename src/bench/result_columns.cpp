#include "bench/result_columns.h"

#include <set>
#include <stdexcept>

namespace bench {
namespace {

std::string quoted(const std::string& cell) {
    if (cell.find_first_of(",\"\n\r") == std::string::npos) return cell;
    std::string out = "\"";
    for (char ch : cell) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return out + '"';
}

std::string cell_text(const nlohmann::json& row, const Column& c) {
    const nlohmann::json& v = row.contains(c.field) ? row[c.field] : nlohmann::json(nullptr);
    const char* stat = c.cell == Cell::median ? "median" : c.cell == Cell::min ? "min" : "max";
    const nlohmann::json cell = c.cell == Cell::value ? v
                                : v.is_object()       ? v.value(stat, nlohmann::json(nullptr))
                                                      : nlohmann::json(nullptr);
    if (cell.is_null()) return "";  // empty cell: not run, not applicable, not yet computed
    return quoted(cell.is_string() ? cell.get<std::string>() : cell.dump());
}

}  // namespace

const std::vector<Column>& result_columns() {
    using enum Cell;
    static const std::vector<Column> table = {{"id", "id", value},
                                              {"index", "index", value},
                                              {"scene", "scene", value},
                                              {"method", "method", value},
                                              {"lights", "lights", value},
                                              {"tessellation", "tessellation", value},
                                              {"cutoff", "cutoff", value},
                                              {"tree_error", "tree_error", value},
                                              {"gbuffer_precision", "gbuffer_precision", value},
                                              {"offset", "offset", value},
                                              {"gbuffer_bytes_per_pixel", "gbuffer_bytes_per_pixel", value},
                                              {"width", "width", value},
                                              {"height", "height", value},
                                              {"gbuffer_ms", "gbuffer_ms", median},
                                              {"culling_ms", "culling_ms", median},
                                              {"light_cut_ms", "light_cut_ms", median},
                                              {"light_tree_build_ms", "light_tree_build_ms", value},
                                              {"lighting_ms", "lighting_ms", median},
                                              {"forward_ms", "forward_ms", median},
                                              {"total_ms", "total_ms", median},
                                              {"total_ms_min", "total_ms", min},
                                              {"total_ms_max", "total_ms", max},
                                              {"wall_ms", "wall_ms", value},
                                              {"exposure", "exposure", value},
                                              {"rmse", "rmse", value},
                                              {"rmse_vs_exact", "rmse_vs_exact", value},
                                              {"max_vs_exact", "max_vs_exact", value},
                                              {"max_relative_vs_exact", "max_relative_vs_exact", value},
                                              {"max_abs_error", "max_abs_error", value},
                                              {"psnr_db", "psnr_db", value},
                                              {"non_finite", "non_finite", value},
                                              {"gbuffer_max_error", "gbuffer_max_error", value},
                                              {"evaluations", "evaluations", value},
                                              {"in_range", "in_range", value},
                                              {"culling_efficiency", "culling_efficiency", value},
                                              {"evaluations_per_s", "evaluations_per_s", value},
                                              {"ceiling_fraction", "ceiling_fraction", value},
                                              {"mean_lights_per_tile", "mean_lights_per_tile", value},
                                              {"coarse_list_tiles", "coarse_list_tiles", value},
                                              {"overflow_tiles", "overflow_tiles", value},
                                              {"own_cut_tiles", "own_cut_tiles", value},
                                              {"all_lights_pixels", "all_lights_pixels", value},
                                              {"lights_below_cutoff", "lights_below_cutoff", value},
                                              {"image", "image", value},
                                              {"error_map", "error_map", value},
                                              {"truth_image", "truth_image", value},
                                              {"flip_mean", "flip_mean", value},
                                              {"flip_p99", "flip_p99", value}};
    return table;
}

std::vector<std::string> csv_columns() {
    std::vector<std::string> out;
    for (const Column& c : result_columns()) out.push_back(c.name);
    return out;
}

void check_row(const nlohmann::json& row) {
    std::set<std::string> fields;
    for (const Column& c : result_columns()) {
        fields.insert(c.field);
        if (!row.contains(c.field))
            throw std::logic_error("bench row lacks the field '" + c.field + "' of the column table");
    }
    for (const auto& [key, _] : row.items())
        if (!fields.count(key)) throw std::logic_error("bench row field '" + key + "' is not in the column table");
}

std::string results_csv(const nlohmann::json& rows) {
    std::string out;
    for (const Column& c : result_columns()) out += (out.empty() ? "" : ",") + c.name;
    out += '\n';
    for (const nlohmann::json& row : rows) {
        std::string line;
        for (const Column& c : result_columns()) line += (&c == &result_columns().front() ? "" : ",") + cell_text(row, c);
        out += line + '\n';
    }
    return out;
}

}  // namespace bench
