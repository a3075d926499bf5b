// One run at a time per output folder: an advisory lock (flock) on a lock file beside it, so
// that two runs into one --out cannot delete or replace each other's files.
#pragma once

#include <filesystem>
#include <string>

namespace io {

class FolderLock {
public:
    // Takes the lock on `lock_file` (created if missing) without waiting. Throws io::IoError,
    // naming `folder`, when another process holds it.
    FolderLock(std::filesystem::path lock_file, const std::string& folder);
    ~FolderLock();  // deletes the lock file, then releases the lock
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

private:
    std::filesystem::path path_;
    int fd_ = -1;
};

}  // namespace io
