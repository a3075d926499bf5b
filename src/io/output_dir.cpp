#include "io/output_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string_view>
#include <system_error>

#include "io/interrupt_cleanup.h"
#include "io/io_error.h"

namespace io {
namespace fs = std::filesystem;
namespace {

// Written into every folder this program creates or moves aside, with the pid of the run: how a
// later run tells its own leftovers from a user's folder of the same name before deleting one.
const char* const marker_name = ".shadelab-output";

fs::path sibling(const fs::path& target, const std::string& suffix) {
    fs::path path = target;
    path += suffix;
    return path;
}

// Links are never followed: a link is the user's, whatever its name.
fs::file_type type_of(const fs::path& path) {
    std::error_code ec;
    return fs::symlink_status(path, ec).type();
}
bool present(const fs::path& path) { return type_of(path) != fs::file_type::not_found; }
bool has_marker(const fs::path& dir) { return type_of(dir / marker_name) == fs::file_type::regular; }

[[noreturn]] void fail(const fs::path& path, const std::string& what, int error) {
    throw IoError(path.string() + ": " + what + ": " + std::strerror(error));
}

void sync_path(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, "cannot open to sync", errno);
    const int rc = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (rc != 0) fail(path, "cannot sync", error);
}

// Data and names reach the disk before a rename publishes them: after a power cut, the renamed
// folder must not hold empty or missing files.
void sync_tree(const fs::path& dir) {
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::recursive_directory_iterator(dir, ec)) sync_path(entry.path());
    if (ec) throw IoError(dir.string() + ": " + ec.message());
    sync_path(dir);
}

void write_marker(const fs::path& dir) {
    const fs::path path = dir / marker_name;
    const std::string text = "pid " + std::to_string(::getpid()) + "\n";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(path, "cannot create", errno);
    errno = ENOSPC;  // what a short write of a few bytes means, which sets no errno
    const bool ok = ::write(fd, text.data(), text.size()) == ssize_t(text.size()) && ::fsync(fd) == 0;
    const int error = errno;
    ::close(fd);
    if (!ok) fail(path, "cannot write", error);
}

bool holds_files_only(const fs::path& dir) {
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec))
        if (type_of(entry.path()) != fs::file_type::regular) return false;
    return !ec;
}

// `target` may be replaced when it is missing, or a folder holding only what a run writes there:
// plain files of the owned names (folders of files for names ending in '/') and the marker. A
// folder or a link under an output file's name is a user's, and would be lost with it.
void check_replaceable(const fs::path& target, const std::vector<std::string>& owned) {
    const fs::file_type type = type_of(target);
    if (type == fs::file_type::not_found) return;
    if (type != fs::file_type::directory)
        throw IoError(target.string() + ": exists and is not a folder (a link is not followed); choose another --out");
    auto is_owned = [&](const std::string& name) { return std::find(owned.begin(), owned.end(), name) != owned.end(); };
    std::error_code ec;
    for (const fs::directory_entry& entry : fs::directory_iterator(target, ec)) {
        const std::string name = entry.path().filename().string();
        const bool as_file = name == marker_name || is_owned(name);
        const bool as_folder = is_owned(name + "/");
        const fs::file_type kind = type_of(entry.path());
        if (as_file && kind == fs::file_type::regular) continue;
        if (as_folder && kind == fs::file_type::directory && holds_files_only(entry.path())) continue;
        throw IoError(target.string() + ": will not replace a folder holding '" + name + "', which " +
                      (as_file || as_folder ? "is not what shadelab writes under that name" : "shadelab did not write") +
                      "; choose another --out");
    }
    if (ec) throw IoError(target.string() + ": " + ec.message());
}

// Leftovers of killed runs, told from a user's folders of the same names by the marker. Called
// with the lock held, which every run holds from before it creates its staging folder until after
// it deletes it: so a marked staging folder is a dead run's. (The pid in the marker is not asked:
// the kernel gives a dead run's pid to the next process or thread, and a test ran into that.)
void recover(const fs::path& target) {
    std::error_code ec;
    const fs::path old = sibling(target, ".shadelab-old");
    if (present(old)) {
        if (type_of(old) != fs::file_type::directory || !has_marker(old))
            throw IoError(old.string() + ": exists and shadelab did not write it; move it away or choose another --out");
        if (!present(target)) {
            // Killed between moving the old output aside and the new one in: the old one is the output.
            fs::rename(old, target, ec);
            if (ec) throw IoError(old.string() + ": cannot put it back at " + target.string() + ": " + ec.message());
        } else {
            fs::remove_all(old, ec);  // killed after the commit, before deleting the old output
            if (ec) throw IoError(old.string() + ": cannot delete: " + ec.message());
        }
    }
    const std::string staging_prefix = target.filename().string() + ".shadelab-partial-";
    std::vector<fs::path> stale, empty;
    for (const fs::directory_entry& entry : fs::directory_iterator(target.parent_path(), ec)) {
        const fs::path& path = entry.path();
        if (!path.filename().string().starts_with(staging_prefix) || type_of(path) != fs::file_type::directory) continue;
        std::error_code empty_ec;
        if (has_marker(path))
            stale.push_back(path);
        else if (!has_marker(path) && fs::is_empty(path, empty_ec))
            empty.push_back(path);  // a run killed between creating its staging folder and marking it
    }
    for (const fs::path& path : stale) fs::remove_all(path, ec);  // best effort: they harm no one
    // remove, not remove_all: an empty folder holds nothing of anyone's, and a full one stays.
    for (const fs::path& path : empty) fs::remove(path, ec);
}

// The absolute --out; never the folder we run in or one above it, which replacing would pull
// from under the user.
fs::path checked_target(fs::path target) {
    if (target.empty()) throw IoError("--out: empty path");
    target = fs::absolute(target).lexically_normal();
    if (!target.has_filename()) target = target.parent_path();
    const fs::path here = fs::current_path().lexically_normal();
    if (std::mismatch(target.begin(), target.end(), here.begin(), here.end()).first == target.end())
        throw IoError(target.string() + ": is the current folder or contains it; choose another --out");
    return target;
}

// Test-only (tests/cli_output_faults.sh): SHADELAB_TEST_COMMIT_FAULT makes one step of commit()
// fail as a disk can ("aside-eio", "commit-eio": that rename fails with EIO) or kills the run
// between the two renames ("kill-between-renames"), faults a test cannot cause on demand.
// Unset, as outside the tests, it changes nothing.
bool test_fault(std::string_view step) {
    const char* fault = std::getenv("SHADELAB_TEST_COMMIT_FAULT");
    return fault != nullptr && fault == step;
}

void rename_step(std::string_view step, const fs::path& from, const fs::path& to, std::error_code& ec) {
    if (test_fault(std::string(step) + "-eio")) {
        ec = std::error_code(EIO, std::generic_category());
        return;
    }
    fs::rename(from, to, ec);
}

}  // namespace

OutputDir::CreatedParents::CreatedParents(const fs::path& target) {
    for (fs::path p = target.parent_path(); !present(p) && p.has_relative_path(); p = p.parent_path())
        created_.insert(created_.begin(), p);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) {
        const std::string reason = target.parent_path().string() + ": cannot create folder: " + ec.message();
        remove_created();  // a constructor that throws runs no destructor
        throw IoError(reason);
    }
}

OutputDir::CreatedParents::~CreatedParents() { remove_created(); }

void OutputDir::CreatedParents::remove_created() {
    std::error_code ec;
    // remove, not remove_all: a folder that something else was put into meanwhile stays.
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) fs::remove(*it, ec);
    created_.clear();
}

OutputDir::OutputDir(fs::path target, std::vector<std::string> owned_names)
    : target_(checked_target(std::move(target))),
      parents_(target_),
      lock_(sibling(target_, ".shadelab-lock"), target_.string()),
      owned_names_(std::move(owned_names)) {
    recover(target_);
    check_replaceable(target_, owned_names_);
    // Unique per run, so that no run deletes another's; beside the target, so that the final
    // rename stays within one filesystem, where it is atomic.
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".shadelab-partial-%ld-%08x", long(::getpid()), unsigned(std::random_device{}()));
    staging_ = sibling(target_, suffix);
    std::error_code ec;
    if (!fs::create_directory(staging_, ec))
        throw IoError(staging_.string() + ": cannot create folder" + (ec ? ": " + ec.message() : ""));
    remove_on_interrupt(staging_);
    try {
        write_marker(staging_);
    } catch (...) {
        fs::remove_all(staging_, ec);
        forget_on_interrupt(staging_);
        throw;
    }
}

OutputDir::~OutputDir() {
    forget_on_interrupt(staging_);
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(staging_, ec);
}

std::string OutputDir::file(const std::string& name) const { return (staging_ / name).string(); }

void OutputDir::commit() {
    try {
        check_replaceable(target_, owned_names_);  // again: files may have been put there during the render
    } catch (const IoError& e) {
        // The finished output is worth keeping: under a name no later run deletes.
        const fs::path kept = sibling(target_, ".shadelab-kept-" + std::to_string(::getpid()));
        std::error_code ec;
        fs::rename(staging_, kept, ec);
        if (ec) throw;
        committed_ = true;  // nothing left to remove
        parents_.keep();
        throw IoError(std::string(e.what()) + " (the finished output is kept in " + kept.string() + ")");
    }
    sync_tree(staging_);
    sync_path(target_.parent_path());
    // Move the old folder aside, the new one in, then delete the old. A kill between the two
    // renames leaves the old output aside, marked, and the next run puts it back.
    const fs::path old = sibling(target_, ".shadelab-old");
    const bool replacing = present(target_);
    std::error_code ec;
    if (replacing) {
        write_marker(target_);  // it may be from before markers, or an empty folder
        rename_step("aside", target_, old, ec);
        if (ec) throw IoError(target_.string() + ": cannot move the old output aside: " + ec.message());
    }
    if (test_fault("kill-between-renames")) std::raise(SIGKILL);
    rename_step("commit", staging_, target_, ec);
    if (ec) {
        const std::string reason = target_.string() + ": cannot move the output into place: " + ec.message();
        if (replacing) {
            fs::rename(old, target_, ec);
            if (ec) throw IoError(reason + "; the old output is in " + old.string() + " (the next run puts it back)");
        }
        throw IoError(reason);
    }
    committed_ = true;
    parents_.keep();
    // The new output is in place: what follows only tidies up, so its errors do not fail the run.
    try {
        sync_path(target_.parent_path());
    } catch (const IoError&) {}
    if (replacing) fs::remove_all(old, ec);
}

}  // namespace io
