#include "io/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "io/interrupt_cleanup.h"
#include "io/io_error.h"

namespace io {

FolderLock::FolderLock(std::filesystem::path lock_file, const std::string& folder) : path_(std::move(lock_file)) {
    // The holder deletes the lock file when it is done, so a run may lock a file that was deleted
    // after it opened it, which no later run can see; such a lock is worthless and taken again.
    for (int attempt = 0; attempt < 100; ++attempt) {
        // O_NOFOLLOW: a link under the lock file's name (even a dangling one) is not ours to follow.
        const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd < 0 && errno == ELOOP)
            throw IoError(path_.string() +
                          ": is a link, which shadelab does not follow; remove it or choose another --out");
        if (fd < 0) throw IoError(path_.string() + ": cannot create lock file: " + std::strerror(errno));
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int error = errno;
            ::close(fd);
            if (error == EWOULDBLOCK)
                throw IoError(folder + ": another shadelab run is writing this folder (it holds " + path_.string() +
                              "); wait for it to end or choose another --out");
            throw IoError(path_.string() + ": cannot lock: " + std::strerror(error));
        }
        struct stat held {
        }, named{};
        if (::fstat(fd, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
            held.st_ino == named.st_ino) {
            fd_ = fd;
            remove_on_interrupt(path_);
            return;
        }
        ::close(fd);
    }
    throw IoError(path_.string() + ": the lock file keeps disappearing; is another program deleting it?");
}

FolderLock::~FolderLock() {
    forget_on_interrupt(path_);
    ::unlink(path_.c_str());  // while still holding the lock, so no other run holds this file
    ::close(fd_);
}

}  // namespace io
