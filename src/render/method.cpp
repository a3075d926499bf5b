#include "render/method.h"

#include <algorithm>
#include <stdexcept>

#include "shared.h"

namespace render {
namespace {

constexpr MethodInfo method_table[] = {
    {Method::deferred,
     "deferred",
     "G-buffer, tiled light culling, compute lighting",
     {true, true, false, false, true, -1},
     '5'},
    {Method::deferred_naive,
     "deferred-naive",
     "G-buffer, compute lighting, every light at every pixel",
     {true, false, false, false, true, -1},
     '4'},
    {Method::deferred_tree,
     "deferred-tree",
     "G-buffer, per tile a light tree cut each pixel proves within --error",
     {true, false, true, true, true, -1},
     '7'},
    {Method::reference,
     "reference",
     "G-buffer, lit by the CPU double-precision model (slow)",
     {true, false, false, false, false, -1},
     '6'},
    {Method::flat,
     "flat",
     "forward: the model per vertex, one colour per triangle",
     {false, false, false, false, false, FORWARD_FLAT},
     '1'},
    {Method::gouraud,
     "gouraud",
     "forward: the model per vertex, colours interpolated",
     {false, false, false, false, false, FORWARD_GOURAUD},
     '2'},
    {Method::forward_phong,
     "forward-phong",
     "forward: normals interpolated, the model per fragment",
     {false, false, false, false, false, FORWARD_PHONG},
     '3'},
};

}  // namespace

std::span<const MethodInfo> methods() { return method_table; }

const MethodInfo& method_info(Method method) {
    for (const MethodInfo& m : method_table)
        if (m.method == method) return m;
    throw std::invalid_argument("unknown method");
}

std::optional<Method> parse_method(std::string_view name) {
    for (const MethodInfo& m : method_table)
        if (name == m.name) return m.method;
    return std::nullopt;
}

std::string method_name(Method method) { return std::string(method_info(method).name); }

std::string method_names(std::string_view separator) {
    std::string names;
    for (const MethodInfo& m : method_table) names += (names.empty() ? "" : std::string(separator)) + std::string(m.name);
    return names;
}

std::string method_help(std::string_view indent) {
    size_t width = 0;
    for (const MethodInfo& m : method_table) width = std::max(width, m.name.size());
    std::string text;
    for (const MethodInfo& m : method_table)
        text += std::string(indent) + std::string(m.name) + std::string(width + 2 - m.name.size(), ' ') +
                std::string(m.summary) + "\n";
    return text;
}

bool is_deferred(Method method) { return method_info(method).passes.gbuffer; }

bool uses_tile_lists(Method method) {
    const MethodPasses& m = method_info(method).passes;
    return m.culling || m.light_cut;
}

MethodPasses method_passes(Method method) { return method_info(method).passes; }

std::vector<std::string> pass_names(Method method) {
    const MethodPasses m = method_passes(method);
    std::vector<std::string> names;
    if (m.gbuffer) names.push_back("gbuffer");
    if (m.culling) names.push_back("culling");
    if (m.tree_build) names.push_back("light_tree_build");
    if (m.light_cut) names.push_back("light_cut");
    if (m.lighting) names.push_back("lighting");
    if (m.forward_mode >= 0) names.push_back("forward");
    return names;
}

}  // namespace render
