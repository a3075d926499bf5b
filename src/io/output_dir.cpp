#include "io/output_dir.h"

#include <algorithm>
#include <system_error>

#include "io/image_files.h"

namespace io {
namespace fs = std::filesystem;
namespace {

// A folder may be replaced when it is empty or holds only what a previous run wrote.
void check_replaceable(const fs::path& target, const std::vector<std::string>& owned) {
    std::error_code ec;
    if (!fs::exists(target, ec)) return;
    if (!fs::is_directory(target, ec)) throw IoError(target.string() + ": exists and is not a folder");
    for (const fs::directory_entry& entry : fs::directory_iterator(target, ec)) {
        const std::string name = entry.path().filename().string();
        if (std::find(owned.begin(), owned.end(), name) == owned.end())
            throw IoError(target.string() + ": will not replace a folder holding '" + name +
                          "', which shadelab did not write; choose another --out");
    }
    if (ec) throw IoError(target.string() + ": " + ec.message());
}

}  // namespace

OutputDir::OutputDir(fs::path target, std::vector<std::string> owned_names)
    : target_(std::move(target)), owned_names_(std::move(owned_names)) {
    if (target_.empty()) throw IoError("--out: empty path");
    target_ = fs::absolute(target_).lexically_normal();
    if (!target_.has_filename()) target_ = target_.parent_path();
    // Replacing the folder we run in (or one above it) would pull the ground from under the user.
    const fs::path here = fs::current_path().lexically_normal();
    if (std::mismatch(target_.begin(), target_.end(), here.begin(), here.end()).first == target_.end())
        throw IoError(target_.string() + ": is the current folder or contains it; choose another --out");
    check_replaceable(target_, owned_names_);
    staging_ = target_;
    staging_ += ".shadelab-partial";  // a name no user folder is likely to have: it is deleted
    std::error_code ec;
    fs::remove_all(staging_, ec);  // left by a run that was killed
    if (!fs::create_directories(staging_, ec) || ec)
        throw IoError(staging_.string() + ": cannot create folder" + (ec ? ": " + ec.message() : ""));
}

OutputDir::~OutputDir() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

std::string OutputDir::file(const std::string& name) const { return (staging_ / name).string(); }

void OutputDir::commit() {
    check_replaceable(target_, owned_names_);  // again: the run may have taken long
    // Move the old folder aside, the new one in, then delete the old: a complete folder is at
    // `target` at every moment but the one between the two renames.
    std::error_code ec;
    fs::path old = target_;
    old += ".shadelab-old";
    fs::remove_all(old, ec);
    const bool replacing = fs::exists(target_, ec);
    if (replacing) {
        fs::rename(target_, old, ec);
        if (ec) throw IoError(target_.string() + ": cannot replace: " + ec.message());
    }
    fs::rename(staging_, target_, ec);
    if (ec) throw IoError(target_.string() + ": cannot move the output into place: " + ec.message());
    committed_ = true;
    if (replacing) fs::remove_all(old, ec);
}

}  // namespace io
