// The rendering methods, once: each one's name, what it does in a line, the passes it runs and its
// key in the viewer. The renderer's passes, the help of render, bench and view, the viewer's method
// keys and the bench's pass columns come from this table, and tests/test_methods.cpp holds the
// README's and docs' lists of methods to it.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace render {

enum class Method {
    deferred,        // G-buffer, tiled light culling, compute lighting over each tile's list
    deferred_naive,  // G-buffer, compute lighting over every light at every pixel
    deferred_tree,   // G-buffer, a per-tile cut of the light tree within the error bound, compute lighting
    reference,       // G-buffer on the GPU, lighting by the CPU double-precision model
    flat,            // forward: the model per vertex, the first vertex's colour over each triangle
    gouraud,         // forward: the model per vertex, colours interpolated
    forward_phong,   // forward: normals interpolated, the model per fragment
};

// The passes a method runs, in this order.
struct MethodPasses {
    // Deferred passes: culling and light_cut fill the tile lists; tree_build refits the light tree
    // on the GPU where the lights moved (render/light_tree_refit_pass.h).
    bool gbuffer, culling, tree_build, light_cut, lighting;
    int forward_mode;  // FORWARD_*, or -1: no forward pass
};

struct MethodInfo {
    Method method;
    std::string_view name;     // --method, results.json, timings.json, the viewer's title
    std::string_view summary;  // what it does, for --help
    MethodPasses passes;
    char viewer_key;  // the key that selects it in the viewer ('1'...)
};

std::span<const MethodInfo> methods();  // every method, the default (deferred) first
const MethodInfo& method_info(Method method);

std::optional<Method> parse_method(std::string_view name);
std::string method_name(Method method);
// The names joined by `separator`: "deferred|deferred-naive|..." for errors, "," for --methods.
std::string method_names(std::string_view separator = "|");
// One line per method, "<indent>NAME  summary", for --help.
std::string method_help(std::string_view indent);
bool is_deferred(Method method);      // has a G-buffer (and so a GBufferContents in its Frame)
bool uses_tile_lists(Method method);  // culling or a light cut fills per-tile lists
MethodPasses method_passes(Method method);
// "gbuffer", "culling", "light_tree_build", "light_cut", "lighting", "forward"
std::vector<std::string> pass_names(Method method);

}  // namespace render
