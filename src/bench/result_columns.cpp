#include "bench/result_columns.h"

#include <cmath>
#include <concepts>
#include <type_traits>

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

// A member's JSON value and its Kind, by its type.
nlohmann::json json_of(const std::string& v) { return v; }
nlohmann::json json_of(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json json_of(std::integral auto v) { return v; }
nlohmann::json json_of(const ImagePath& v) { return v.path; }
nlohmann::json json_of(const PassTimes& v) {
    return {{"median", json_of(v.median)}, {"min", json_of(v.min)}, {"max", json_of(v.max)}};
}
template <class T>
nlohmann::json json_of(const std::optional<T>& v) {
    return v ? json_of(*v) : nlohmann::json(nullptr);
}

template <class T>
constexpr Kind kind_of() {
    if constexpr (std::is_same_v<T, std::string>)
        return Kind::text;
    else if constexpr (std::is_same_v<T, std::optional<std::string>>)
        return Kind::optional_text;
    else if constexpr (std::is_integral_v<T>)
        return Kind::whole;
    else if constexpr (std::is_same_v<T, std::optional<int>>)
        return Kind::count;
    else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>)
        return Kind::number;
    else if constexpr (std::is_same_v<T, PassTimes> || std::is_same_v<T, std::optional<PassTimes>>)
        return Kind::pass_times;
    else if constexpr (std::is_same_v<T, ImagePath>)
        return Kind::image;
    else
        static_assert(sizeof(T) == 0, "a Row member of a type results.json has no kind for");
}

// The column of a member, named as its field; a statistic of a pass-time member under its own name.
template <class T>
Column field(const char* name, T Row::*member, Cell cell = Cell::value) {
    return {name, name, cell, kind_of<T>(), [member](const Row& r) { return json_of(r.*member); }};
}
template <class T>
Column statistic(const char* name, const char* field_name, T Row::*member, Cell cell) {
    return {name, field_name, cell, kind_of<T>(), [member](const Row& r) { return json_of(r.*member); }};
}

}  // namespace

const std::vector<Column>& result_columns() {
    static const std::vector<Column> table = {field("id", &Row::id),
                                              field("index", &Row::index),
                                              field("scene", &Row::scene),
                                              field("method", &Row::method),
                                              field("lights", &Row::lights),
                                              field("tessellation", &Row::tessellation),
                                              field("cutoff", &Row::cutoff),
                                              field("tree_error", &Row::tree_error),
                                              field("tree_shading", &Row::tree_shading),
                                              field("gbuffer_precision", &Row::gbuffer_precision),
                                              field("offset", &Row::offset),
                                              field("gbuffer_bytes_per_pixel", &Row::gbuffer_bytes_per_pixel),
                                              field("width", &Row::width),
                                              field("height", &Row::height),
                                              field("gbuffer_ms", &Row::gbuffer_ms, Cell::median),
                                              field("culling_ms", &Row::culling_ms, Cell::median),
                                              field("light_cut_ms", &Row::light_cut_ms, Cell::median),
                                              field("light_tree_build_ms", &Row::light_tree_build_ms, Cell::median),
                                              field("light_tree_host_ms", &Row::light_tree_host_ms),
                                              field("lighting_ms", &Row::lighting_ms, Cell::median),
                                              field("forward_ms", &Row::forward_ms, Cell::median),
                                              field("total_ms", &Row::total_ms, Cell::median),
                                              statistic("total_ms_min", "total_ms", &Row::total_ms, Cell::min),
                                              statistic("total_ms_max", "total_ms", &Row::total_ms, Cell::max),
                                              field("wall_ms", &Row::wall_ms),
                                              field("exposure", &Row::exposure),
                                              field("rmse", &Row::rmse),
                                              field("rmse_vs_exact", &Row::rmse_vs_exact),
                                              field("max_vs_exact", &Row::max_vs_exact),
                                              field("max_relative_vs_exact", &Row::max_relative_vs_exact),
                                              field("tile_seams", &Row::tile_seams),
                                              field("tile_seam_max", &Row::tile_seam_max),
                                              field("flicker_pixels", &Row::flicker_pixels),
                                              field("flicker_stable_pixels", &Row::flicker_stable_pixels),
                                              field("flicker_max", &Row::flicker_max),
                                              field("error_bound_max", &Row::error_bound_max),
                                              field("error_bound_mean", &Row::error_bound_mean),
                                              field("max_abs_error", &Row::max_abs_error),
                                              field("psnr_db", &Row::psnr_db),
                                              field("non_finite", &Row::non_finite),
                                              field("gbuffer_max_error", &Row::gbuffer_max_error),
                                              field("evaluations", &Row::evaluations),
                                              field("in_range", &Row::in_range),
                                              field("culling_efficiency", &Row::culling_efficiency),
                                              field("evaluations_per_s", &Row::evaluations_per_s),
                                              field("ceiling_fraction", &Row::ceiling_fraction),
                                              field("mean_lights_per_tile", &Row::mean_lights_per_tile),
                                              field("coarse_list_tiles", &Row::coarse_list_tiles),
                                              field("overflow_tiles", &Row::overflow_tiles),
                                              field("own_cut_tiles", &Row::own_cut_tiles),
                                              field("all_lights_pixels", &Row::all_lights_pixels),
                                              field("lights_below_cutoff", &Row::lights_below_cutoff),
                                              field("image", &Row::image),
                                              field("error_map", &Row::error_map),
                                              field("truth_image", &Row::truth_image),
                                              field("flip_mean", &Row::flip_mean),
                                              field("flip_p99", &Row::flip_p99)};
    return table;
}

std::vector<std::string> csv_columns() {
    std::vector<std::string> out;
    for (const Column& c : result_columns()) out.push_back(c.name);
    return out;
}

nlohmann::json row_json(const Row& row) {
    nlohmann::json out = nlohmann::json::object();
    for (const Column& c : result_columns()) out[c.field] = c.value(row);
    return out;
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
