#include "io/json_file.h"

#include <filesystem>
#include <fstream>

#include "io/io_error.h"

namespace io {

// Written beside the target and renamed into place, as the images are (image_files.cpp): a full
// disk or a crash leaves no truncated file under the real name.
void write_json(const std::string& path, const nlohmann::json& json) {
    const std::string temp = path + ".partial";
    std::error_code ec;
    {
        std::ofstream out(temp);
        out << json.dump(2) << '\n';
        out.close();
        if (!out) {
            std::filesystem::remove(temp, ec);
            throw IoError(path + ": cannot write");
        }
    }
    std::filesystem::rename(temp, path, ec);
    if (ec) {
        const std::string why = ec.message();
        std::filesystem::remove(temp, ec);
        throw IoError(path + ": cannot write: " + why);
    }
}

}  // namespace io
