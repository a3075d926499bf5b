// shadelab: a Vulkan compute-based deferred shader. `shadelab --help` lists the subcommands.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/commands.h"
#include "io/interrupt_cleanup.h"
#include "scene/message_format.h"

namespace {

const char* const usage =
    "usage: shadelab <command> [flags]\n"
    "\n"
    "commands:\n"
    "  render   render one scene with one method into --out DIR (EXR, PNG, JSON)\n"
    "  bench    the benchmark: sweep methods, light counts, tessellation and cutoffs; time\n"
    "           every pass and measure the error against exact geometry (CSV, JSON, report)\n"
    "  view     a window onto the same passes: fly the camera, switch methods and views live\n"
    "\n"
    "`shadelab <command> --help` lists a command's flags.\n";

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        std::fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    io::install_interrupt_cleanup();  // before the Vulkan driver starts its threads
    const std::string command = argv[1];
    const std::vector<std::string> args(argv + 2, argv + argc);
    try {
        if (command == "render") return app::run_render(args);
        if (command == "bench") return app::run_bench(args);
        if (command == "view") return app::run_view(args);
        std::fprintf(stderr, "shadelab: unknown command '%s'\n%s", scene::printable(command).c_str(), usage);
        return 2;
    } catch (const app::CliError& e) {
        std::fprintf(stderr, "shadelab %s: %s\n", command.c_str(), scene::printable(e.what()).c_str());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab %s: %s\n", command.c_str(), scene::printable(e.what()).c_str());
        return 1;
    }
}
