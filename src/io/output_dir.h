// An output folder that appears complete or not at all: files are written into a staging
// folder beside it, which replaces the target only when commit() is called. One run at a time
// may write a given folder (FolderLock), from the constructor until the destructor. A run that
// fails leaves nothing behind (not even the parent folders it created for --out), and one ended
// by SIGINT or SIGTERM removes its staging folder (io/interrupt_cleanup.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "io/folder_lock.h"

namespace io {

class OutputDir {
public:
    // `owned_names` are what a run writes into `target`: file names, and folder names ending in
    // '/' (each holding files only). `target` is replaced only when it holds nothing else, each
    // of the right kind; a link is never followed. Takes the lock, puts back an output that a
    // killed run left aside and deletes dead runs' staging folders. Throws io::IoError when
    // `target` cannot be used.
    OutputDir(std::filesystem::path target, std::vector<std::string> owned_names);
    ~OutputDir();  // removes the staging folder unless committed
    OutputDir(const OutputDir&) = delete;
    OutputDir& operator=(const OutputDir&) = delete;

    std::string file(const std::string& name) const;  // path inside the staging folder
    std::string target() const { return target_.string(); }
    // Replaces `target` with the staging folder. When `target` has gained files that are not a
    // run's meanwhile, the finished output is kept beside it under another name, which the error
    // names, instead of being thrown away.
    void commit();

private:
    // The folders above `target` that did not exist and were created for it; removed again (those
    // still empty) unless the output was committed.
    class CreatedParents {
    public:
        explicit CreatedParents(const std::filesystem::path& target);
        ~CreatedParents();
        CreatedParents(const CreatedParents&) = delete;
        CreatedParents& operator=(const CreatedParents&) = delete;
        void keep() { created_.clear(); }

    private:
        void remove_created();
        std::vector<std::filesystem::path> created_;  // outermost first
    };

    std::filesystem::path target_;
    CreatedParents parents_;
    FolderLock lock_;
    std::vector<std::string> owned_names_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

}  // namespace io
