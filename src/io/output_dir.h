// An output folder that appears complete or not at all: files are written into a staging
// folder beside it, which replaces the target only when commit() is called.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace io {

class OutputDir {
public:
    // `owned_names` are the files a previous run may have left in `target`: only a folder that
    // holds nothing else is replaced. Throws io::IoError when `target` cannot be used.
    OutputDir(std::filesystem::path target, std::vector<std::string> owned_names);
    ~OutputDir();  // removes the staging folder unless committed
    OutputDir(const OutputDir&) = delete;
    OutputDir& operator=(const OutputDir&) = delete;

    std::string file(const std::string& name) const;  // path inside the staging folder
    std::string target() const { return target_.string(); }
    void commit();

private:
    std::filesystem::path target_, staging_;
    std::vector<std::string> owned_names_;
    bool committed_ = false;
};

}  // namespace io
