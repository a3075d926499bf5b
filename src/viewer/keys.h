// The viewer's keys, by the names the script and --help use, and what each does.
#pragma once

#include <optional>
#include <string>

namespace viewer {

// GLFW key code of a name ("W", "1", "HOME", "PLUS", ...); nullopt for an unknown name.
std::optional<int> key_code(const std::string& name);

// One line per key (the method keys from render/method.h), for --help.
std::string key_help();

}  // namespace viewer
