#include "io/json_file.h"

#include <fstream>

#include "io/io_error.h"

namespace io {

void write_json(const std::string& path, const nlohmann::json& json) {
    std::ofstream out(path);
    out << json.dump(2) << '\n';
    out.close();
    if (!out) throw IoError(path + ": cannot write");
}

}  // namespace io
