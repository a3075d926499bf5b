// A file read whole, but never more than a limit: in chunks, up to one byte past it, since a
// device such as /dev/zero, or a pipe, has no size to ask for first. The scene file, results.json
// and the viewer's script are read this way; each caller words its own errors.
#pragma once

#include <cstddef>
#include <string>

namespace scene {

struct BoundedRead {
    enum class Status { ok, cannot_open, cannot_read, too_large };
    Status status = Status::ok;
    int error = 0;     // errno of cannot_open and cannot_read
    std::string text;  // ok: the whole file
};

BoundedRead read_bounded(const std::string& path, std::size_t max_bytes);

}  // namespace scene
