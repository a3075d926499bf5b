// The shadelab subcommands; each is a thin layer over render/ and io/.
#pragma once

#include <string>
#include <vector>

namespace app {

int run_render(const std::vector<std::string>& args);
std::string render_help();

int run_bench(const std::vector<std::string>& args);
std::string bench_help();

int run_view(const std::vector<std::string>& args);
extern const char* const view_help;

}  // namespace app
