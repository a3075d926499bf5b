// A bound on how deeply JSON arrays and objects nest, checked before any parser sees the text:
// tinygltf converts JSON recursively and overflows the stack (a segfault, not an error) on
// deeply nested input, and nlohmann's dump() and comparisons recurse too.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace scene {

// Deeper than any real scene or glTF file (docs/scene-format.md states it), and far below the
// depth at which the recursive parsers run out of stack, even under AddressSanitizer.
constexpr std::size_t max_json_depth = 256;

// Throws SceneError "SOURCE: WHERE line L, column C: ..." at the first '[' or '{' (outside
// strings) that opens level max_json_depth + 1. `where` prefixes the position (e.g. "GLB JSON
// chunk, "). Malformed text is left to the parser: this only counts brackets.
void check_json_nesting(std::string_view text, const std::string& source, const std::string& where = "");

}  // namespace scene
