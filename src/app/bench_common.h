// What the commands of `shadelab bench` share: its flags' lists, what ran a study, its output
// folder's names and the Python report that follows a run. bench_command.cpp holds the sweep,
// --merge and --compare; bench_studies.cpp the area-light and light-count studies.
#pragma once

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "scene/message_format.h"

namespace gpu {
struct Context;
}

namespace app {

// A list bound as people write it: 1000000 for counts, 1e+30 for numbers (not 1000000000000000019884...).
template <typename T>
std::string bound_text(T bound) {
    if constexpr (std::is_integral_v<T>)
        return std::to_string(bound);
    else
        return scene::format_number(bound);
}

template <typename T>
std::vector<T> parse_list(const std::string& flag, const std::string& text, T lo, T hi) {
    std::vector<T> out;
    std::stringstream items(text);
    for (std::string item; std::getline(items, item, ',');) {
        std::istringstream in(item);
        T v{};
        if (item.empty() || std::isspace(static_cast<unsigned char>(item.front())) || !(in >> v) || !in.eof() ||
            !(v >= lo && v <= hi))
            throw CliError("--" + flag + ": '" + item + "' is not a number in [" + bound_text(lo) + ", " + bound_text(hi) +
                           "]");
        // A value given twice would make two rows of one id, sharing one image.
        if (std::find(out.begin(), out.end(), v) != out.end())
            throw CliError("--" + flag + ": '" + item + "' is given twice");
        out.push_back(v);
    }
    if (out.empty() || text.back() == ',') throw CliError("--" + flag + ": '" + text + "' has an empty item");
    return out;
}

// What ran a sweep or study: results.json's, area_lights.json's and scale.json's "machine".
nlohmann::json machine_json(const gpu::Context& ctx);

void write_text(const std::string& path, const std::string& text);

// What a bench run writes into its --out folder (io::OutputDir's names).
extern const std::vector<std::string> output_names;

// tools/`script` (report.py, area_report.py or scale_report.py) on the finished folder, unless
// --no-report or the Python part is missing. `wrote`: the files already written, for the messages.
void run_report(const Flags& flags, const std::string& out, const std::string& target,
                const std::string& script = "report.py", const std::string& wrote = "results.csv and results.json");

// --scenes area and --scenes scale (bench_studies.cpp).
int area_study(const Flags& flags);
int scale_study(const Flags& flags);

}  // namespace app
