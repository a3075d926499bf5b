// The one error type of io/: every failure (bad arguments, a file that cannot be read, written,
// locked or renamed) is an IoError whose message names the path, so callers can print it as the
// one-line error.
#pragma once

#include <stdexcept>

namespace io {

struct IoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace io
