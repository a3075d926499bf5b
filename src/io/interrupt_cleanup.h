// What an interrupted run (SIGINT, SIGTERM, SIGHUP) removes before it ends: the staging folders
// and lock files of its output folders, which would otherwise wait for the next run to find them.
#pragma once

#include <filesystem>

namespace io {

// Called once from main() before any other thread starts: blocks the three signals (those not
// ignored already) in every thread, and starts the one thread that waits for them, removes what
// is registered, then ends the program by the same signal (its exit status says so).
void install_interrupt_cleanup();

// A file or folder (removed with all it holds) to remove on interruption, until forgotten.
void remove_on_interrupt(const std::filesystem::path& path);
void forget_on_interrupt(const std::filesystem::path& path);

}  // namespace io
