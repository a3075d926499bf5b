// Command-line flags: a small parser that names the flag in every error.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene_budget.h"

namespace app {

struct CliError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Flags of the form --name VALUE or --name (switches). Unknown flags are errors.
class Flags {
public:
    // `with_value` and `switches` list the flags the command accepts, without the dashes.
    Flags(const std::vector<std::string>& args, const std::vector<std::string>& with_value,
          const std::vector<std::string>& switches);

    bool has(const std::string& name) const { return values_.count(name) > 0; }
    std::optional<std::string> text(const std::string& name) const;
    // Integer in [lo, hi]; none when the flag is absent.
    std::optional<long long> integer(const std::string& name, long long lo, long long hi) const;
    std::optional<double> number(const std::string& name, double lo, double hi) const;
    // A size in bytes: a positive number with an optional K, M, G or T (powers of 1024; "2G", "1.5GiB").
    std::optional<std::uint64_t> bytes(const std::string& name) const;
    // "WxH", each in [1, max_edge].
    std::optional<std::pair<int, int>> size(const std::string& name, int max_edge) const;

private:
    std::map<std::string, std::string> values_;
};

// --max-memory SIZE, else scene::default_memory_budget().
scene::MemoryBudget memory_budget(const Flags& flags);

// --tree-min-lights N (Scene::tree_min_lights), if given.
std::optional<int> tree_min_lights(const Flags& flags);

}  // namespace app
