// Bad scene input, from a scene file or a glTF file.
#pragma once

#include <stdexcept>

namespace scene {

// what() is one line: "FILE: FIELD: problem" (or "FILE: line L, column C: problem" for JSON syntax
// errors), ready to print as it is.
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace scene
