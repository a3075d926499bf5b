#include "app/bench_common.h"

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "gpu/context.h"
#include "io/run_program.h"

namespace app {
namespace {

std::string now_utc() {
    const std::time_t t = std::time(nullptr);
    char text[32];
    std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
    return text;
}

std::string cpu_name() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

// The commit of the source tree this binary was built from, or "unknown" (no git, not a checkout).
std::string source_commit() {
    io::ProgramResult r = io::run_program({"git", "-C", SHADELAB_SOURCE_DIR, "rev-parse", "--short", "HEAD"}, {true, true});
    while (!r.output.empty() && (r.output.back() == '\n' || r.output.back() == '\r')) r.output.pop_back();
    return r.ok && !r.output.empty() ? r.output : "unknown";
}

}  // namespace

nlohmann::json machine_json(const gpu::Context& ctx) {
    return {{"device", ctx.device_name()},
            {"driver", ctx.driver_info},
            {"cpu", cpu_name()},
            {"commit", source_commit()},
            {"date", now_utc()}};
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write");
}

const std::vector<std::string> output_names = {"results.json", "results.csv",   "images/",          "charts/",
                                               "report.html",  "roofline.json", "area_lights.json", "area_lights.csv",
                                               "scale.json",   "scale.csv"};

void run_report(const Flags& flags, const std::string& out, const std::string& target, const std::string& script,
                const std::string& wrote) {
    // SHADELAB_REPORT_PYTHON: another interpreter with the report's packages (the tests' stand-in).
    const char* interpreter = std::getenv("SHADELAB_REPORT_PYTHON");
    const std::string python = interpreter && *interpreter ? interpreter : SHADELAB_SOURCE_DIR "/tools/.venv/bin/python";
    const std::string report = SHADELAB_SOURCE_DIR "/tools/" + script;
    if (flags.has("no-report")) {
        std::fprintf(stderr, "shadelab bench: wrote %s/%s\n", out.c_str(), wrote.c_str());
    } else if (!std::filesystem::exists(python)) {
        std::fprintf(stderr,
                     "shadelab bench: wrote %s/%s; charts, FLIP and report.html need the Python part: bash "
                     "tools/setup_report.sh, then %s %s %s\n",
                     out.c_str(), wrote.c_str(), python.c_str(), report.c_str(), target.c_str());
    } else {
        // An argument vector, no shell: --out may hold any character.
        const io::ProgramResult r = io::run_program({python, report, target});
        if (!r.ok)
            throw std::runtime_error("wrote " + out + "/" + wrote + ", but tools/" + script + " " + r.status +
                                     " (no charts, FLIP or report.html)");
        std::fprintf(stderr, "shadelab bench: report at %s/report.html\n", out.c_str());
    }
}

}  // namespace app
