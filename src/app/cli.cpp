#include "app/cli.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "scene/message_format.h"

namespace app {
namespace {

// strtol and strtod skip leading white space, and stop quietly at the first character they
// cannot read: a number is only taken when it starts at the first character and ends at the last.
bool starts_with_space(const std::string& text) {
    return !text.empty() && std::isspace(static_cast<unsigned char>(text.front()));
}

}  // namespace

Flags::Flags(const std::vector<std::string>& args, const std::vector<std::string>& with_value,
             const std::vector<std::string>& switches) {
    const auto listed = [](const std::vector<std::string>& list, const std::string& name) {
        return std::find(list.begin(), list.end(), name) != list.end();
    };
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg.rfind("--", 0) != 0) throw CliError("unexpected argument '" + arg + "'");
        const std::string name = arg.substr(2);
        if (values_.count(name)) throw CliError("--" + name + " given twice");
        if (listed(switches, name)) {
            values_[name] = "";
        } else if (listed(with_value, name)) {
            if (i + 1 >= args.size()) throw CliError("--" + name + " needs a value");
            values_[name] = args[++i];
        } else {
            throw CliError("unknown flag '" + arg + "' (see --help)");
        }
    }
}

std::optional<std::string> Flags::text(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::optional<long long> Flags::integer(const std::string& name, long long lo, long long hi) const {
    auto value = text(name);
    if (!value) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(value->c_str(), &end, 10);
    if (value->empty() || starts_with_space(*value) || *end != '\0' || errno == ERANGE)
        throw CliError("--" + name + ": '" + *value + "' is not an integer");
    if (v < lo || v > hi)
        throw CliError("--" + name + ": " + *value + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "]");
    return v;
}

std::optional<double> Flags::number(const std::string& name, double lo, double hi) const {
    auto value = text(name);
    if (!value) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(value->c_str(), &end);
    if (value->empty() || starts_with_space(*value) || *end != '\0' || !std::isfinite(v))
        throw CliError("--" + name + ": '" + *value + "' is not a finite number");
    if (v < lo || v > hi)
        throw CliError("--" + name + ": " + *value + " is out of range [" + scene::format_number(lo) + ", " +
                       scene::format_number(hi) + "]");
    return v;
}

std::optional<std::pair<int, int>> Flags::size(const std::string& name, int max_edge) const {
    auto value = text(name);
    if (!value) return std::nullopt;
    const size_t x = value->find('x');
    const auto edge = [&](const std::string& part) {
        char* end = nullptr;
        const long v = std::strtol(part.c_str(), &end, 10);
        if (part.empty() || starts_with_space(part) || *end != '\0' || v < 1 || v > max_edge)
            throw CliError("--" + name + ": '" + *value + "' is not WxH with W and H in [1, " + std::to_string(max_edge) +
                           "]");
        return int(v);
    };
    if (x == std::string::npos) throw CliError("--" + name + ": '" + *value + "' is not WxH (e.g. 1280x720)");
    return std::pair{edge(value->substr(0, x)), edge(value->substr(x + 1))};
}

std::optional<std::uint64_t> Flags::bytes(const std::string& name) const {
    auto value = text(name);
    if (!value) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(value->c_str(), &end);
    std::string unit(end);
    if (unit.ends_with("iB"))
        unit.erase(unit.size() - 2);
    else if (unit.ends_with("B"))
        unit.erase(unit.size() - 1);
    static const std::string units = "KMGT";
    const std::size_t power = unit.empty() ? 0 : unit.size() == 1 ? units.find(char(std::toupper(unit[0]))) + 1 : 0;
    const double bytes = v * std::pow(1024.0, double(power));
    if (end == value->c_str() || (!unit.empty() && power == 0) || !std::isfinite(v) || v <= 0.0 || !(bytes < 0x1p64))
        throw CliError("--" + name + ": '" + *value +
                       "' is not a size in bytes (e.g. 2G, 512M; K, M, G, T are powers of 1024)");
    return std::uint64_t(bytes);
}

scene::MemoryBudget memory_budget(const Flags& flags) {
    if (auto bytes = flags.bytes("max-memory")) return {*bytes, "--max-memory " + *flags.text("max-memory")};
    return scene::default_memory_budget();
}

std::optional<int> tree_min_lights(const Flags& flags) {
    const auto n = flags.integer("tree-min-lights", 0, std::numeric_limits<int>::max());
    return n ? std::optional<int>(int(*n)) : std::nullopt;
}

}  // namespace app
