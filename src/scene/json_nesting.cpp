#include "scene/json_nesting.h"

#include "scene/scene_error.h"

namespace scene {

void check_json_nesting(std::string_view text, const std::string& source, const std::string& where) {
    std::size_t depth = 0, line = 1, line_start = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') {
                ++i;  // the escaped character cannot end the string
            } else if (c == '"') {
                in_string = false;
            } else if (c == '\n') {  // invalid JSON, but the count stays right for the parser's message
                ++line;
                line_start = i + 1;
            }
            continue;
        }
        if (c == '"') {
            in_string = true;
        } else if (c == '\n') {
            ++line;
            line_start = i + 1;
        } else if (c == '[' || c == '{') {
            if (++depth > max_json_depth)
                throw SceneError(source + ": " + where + "line " + std::to_string(line) + ", column " +
                                 std::to_string(i - line_start + 1) + ": arrays and objects nest deeper than " +
                                 std::to_string(max_json_depth) + " levels");
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
}

}  // namespace scene
