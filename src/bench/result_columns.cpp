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
    static const std::vector<Column> table = {{"id", "id", value, Kind::text},
                                              {"index", "index", value, Kind::whole},
                                              {"scene", "scene", value, Kind::text},
                                              {"method", "method", value, Kind::text},
                                              {"lights", "lights", value, Kind::whole},
                                              {"tessellation", "tessellation", value, Kind::whole},
                                              {"cutoff", "cutoff", value, Kind::number},
                                              {"tree_error", "tree_error", value, Kind::number},
                                              {"gbuffer_precision", "gbuffer_precision", value, Kind::optional_text},
                                              {"offset", "offset", value, Kind::number},
                                              {"gbuffer_bytes_per_pixel", "gbuffer_bytes_per_pixel", value, Kind::whole},
                                              {"width", "width", value, Kind::whole},
                                              {"height", "height", value, Kind::whole},
                                              {"gbuffer_ms", "gbuffer_ms", median, Kind::pass_times},
                                              {"culling_ms", "culling_ms", median, Kind::pass_times},
                                              {"light_cut_ms", "light_cut_ms", median, Kind::pass_times},
                                              {"light_tree_build_ms", "light_tree_build_ms", value, Kind::number},
                                              {"lighting_ms", "lighting_ms", median, Kind::pass_times},
                                              {"forward_ms", "forward_ms", median, Kind::pass_times},
                                              {"total_ms", "total_ms", median, Kind::pass_times},
                                              {"total_ms_min", "total_ms", min, Kind::pass_times},
                                              {"total_ms_max", "total_ms", max, Kind::pass_times},
                                              {"wall_ms", "wall_ms", value, Kind::number},
                                              {"exposure", "exposure", value, Kind::number},
                                              {"rmse", "rmse", value, Kind::number},
                                              {"rmse_vs_exact", "rmse_vs_exact", value, Kind::number},
                                              {"max_vs_exact", "max_vs_exact", value, Kind::number},
                                              {"max_relative_vs_exact", "max_relative_vs_exact", value, Kind::number},
                                              {"tile_seams", "tile_seams", value, Kind::count},
                                              {"tile_seam_max", "tile_seam_max", value, Kind::number},
                                              {"flicker_pixels", "flicker_pixels", value, Kind::count},
                                              {"flicker_stable_pixels", "flicker_stable_pixels", value, Kind::count},
                                              {"flicker_max", "flicker_max", value, Kind::number},
                                              {"error_bound_max", "error_bound_max", value, Kind::number},
                                              {"error_bound_mean", "error_bound_mean", value, Kind::number},
                                              {"max_abs_error", "max_abs_error", value, Kind::number},
                                              {"psnr_db", "psnr_db", value, Kind::number},
                                              {"non_finite", "non_finite", value, Kind::count},
                                              {"gbuffer_max_error", "gbuffer_max_error", value, Kind::number},
                                              {"evaluations", "evaluations", value, Kind::count},
                                              {"in_range", "in_range", value, Kind::count},
                                              {"culling_efficiency", "culling_efficiency", value, Kind::number},
                                              {"evaluations_per_s", "evaluations_per_s", value, Kind::number},
                                              {"ceiling_fraction", "ceiling_fraction", value, Kind::number},
                                              {"mean_lights_per_tile", "mean_lights_per_tile", value, Kind::number},
                                              {"coarse_list_tiles", "coarse_list_tiles", value, Kind::count},
                                              {"overflow_tiles", "overflow_tiles", value, Kind::count},
                                              {"own_cut_tiles", "own_cut_tiles", value, Kind::count},
                                              {"all_lights_pixels", "all_lights_pixels", value, Kind::count},
                                              {"lights_below_cutoff", "lights_below_cutoff", value, Kind::count},
                                              {"image", "image", value, Kind::image},
                                              {"error_map", "error_map", value, Kind::image},
                                              {"truth_image", "truth_image", value, Kind::image},
                                              {"flip_mean", "flip_mean", value, Kind::number},
                                              {"flip_p99", "flip_p99", value, Kind::number}};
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
