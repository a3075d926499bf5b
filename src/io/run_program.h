// Another program run with an argument vector (posix_spawnp), never through a shell: a path the
// user gave (an --out with a quote in it) stays one argument, whatever it contains.
#pragma once

#include <string>
#include <vector>

namespace io {

struct ProgramResult {
    bool ok = false;     // started and exited with status 0
    std::string status;  // in words: "exited with status 3", "killed by signal 11 (Segmentation fault)"
    std::string output;  // its standard output, when captured
};

struct ProgramOptions {
    bool capture_output = false;  // else its standard output is ours
    bool discard_errors = false;  // its standard error to /dev/null, else to ours
};

// Runs argv[0] (searched on PATH when it has no '/') with `argv` and waits for it. Never throws
// for the program's own failures: a program that cannot start is a result whose status says why.
ProgramResult run_program(const std::vector<std::string>& argv, ProgramOptions options = {});

// A wait status (waitpid) in words.
std::string describe_wait_status(int wait_status);

}  // namespace io
