#include "io/run_program.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

extern char** environ;

namespace io {

std::string describe_wait_status(int wait_status) {
    if (WIFEXITED(wait_status)) return "exited with status " + std::to_string(WEXITSTATUS(wait_status));
    if (WIFSIGNALED(wait_status)) {
        const int sig = WTERMSIG(wait_status);
        const char* name = strsignal(sig);
        return "killed by signal " + std::to_string(sig) + (name ? std::string(" (") + name + ")" : "");
    }
    return "ended with wait status " + std::to_string(wait_status);
}

ProgramResult run_program(const std::vector<std::string>& argv, ProgramOptions options) {
    const bool capture_output = options.capture_output;
    ProgramResult result;
    if (argv.empty()) {
        result.status = "no program given";
        return result;
    }
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);

    int pipe_fds[2] = {-1, -1};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (capture_output) {
        if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
            result.status = std::string("could not start: pipe: ") + std::strerror(errno);
            posix_spawn_file_actions_destroy(&actions);
            return result;
        }
        // dup2 clears close-on-exec on the copy, so only the write end reaches the child as stdout.
        posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
    }
    if (options.discard_errors) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    // The child starts with no signal blocked and default actions: this program blocks SIGINT and
    // SIGTERM in its threads (io/interrupt_cleanup.h), which the child must not inherit.
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
    posix_spawnattr_setsigmask(&attributes, &none);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    pid_t pid = 0;
    const int spawn_error = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (capture_output) ::close(pipe_fds[1]);
    if (spawn_error != 0) {
        if (capture_output) ::close(pipe_fds[0]);
        result.status = std::string("could not start: ") + std::strerror(spawn_error);
        return result;
    }
    if (capture_output) {
        char buf[4096];
        for (ssize_t n; (n = ::read(pipe_fds[0], buf, sizeof buf)) != 0;) {
            if (n < 0) {
                if (errno == EINTR) continue;
                break;
            }
            result.output.append(buf, size_t(n));
        }
        ::close(pipe_fds[0]);
    }
    int wait_status = 0;
    while (::waitpid(pid, &wait_status, 0) < 0)
        if (errno != EINTR) {
            result.status = std::string("could not wait for it: ") + std::strerror(errno);
            return result;
        }
    result.ok = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
    result.status = describe_wait_status(wait_status);
    return result;
}

}  // namespace io
