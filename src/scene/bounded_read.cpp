#include "scene/bounded_read.h"

#include <cerrno>
#include <fstream>

namespace scene {

BoundedRead read_bounded(const std::string& path, std::size_t max_bytes) {
    BoundedRead r;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        r.status = BoundedRead::Status::cannot_open;
        r.error = errno;
        return r;
    }
    char chunk[1 << 16];
    while (r.text.size() <= max_bytes && in.read(chunk, sizeof chunk).gcount() > 0)
        r.text.append(chunk, std::size_t(in.gcount()));
    if (in.bad()) {
        r.status = BoundedRead::Status::cannot_read;
        r.error = errno;
    } else if (r.text.size() > max_bytes) {
        r.status = BoundedRead::Status::too_large;
    }
    if (r.status != BoundedRead::Status::ok) r.text.clear();
    return r;
}

}  // namespace scene
