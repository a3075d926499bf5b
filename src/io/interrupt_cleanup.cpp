#include "io/interrupt_cleanup.h"

#include <pthread.h>
#include <signal.h>

#include <mutex>
#include <set>
#include <thread>

namespace io {
namespace {

std::mutex registry_mutex;
std::set<std::filesystem::path>& registry() {
    static std::set<std::filesystem::path> paths;
    return paths;
}

// Those not ignored: a signal ignored from the start (a background job's SIGINT, nohup's SIGHUP)
// stays ignored, as the program that started this one asked.
sigset_t interrupting_signals() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction current {};
        if (sigaction(sig, nullptr, &current) == 0 && current.sa_handler != SIG_IGN) sigaddset(&set, sig);
    }
    return set;
}

}  // namespace

void install_interrupt_cleanup() {
    const sigset_t set = interrupting_signals();
    // Threads started later (the Vulkan driver's among them) inherit the mask, so only the waiting
    // thread below ever receives these signals, and it is free to take locks and remove files,
    // which a signal handler is not.
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
    std::thread([set] {
        int sig = 0;
        if (sigwait(&set, &sig) != 0) return;
        {
            std::lock_guard lock(registry_mutex);
            std::error_code ec;
            for (const std::filesystem::path& p : registry()) std::filesystem::remove_all(p, ec);
        }
        signal(sig, SIG_DFL);
        sigset_t one;
        sigemptyset(&one);
        sigaddset(&one, sig);
        pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
        raise(sig);
    }).detach();
}

void remove_on_interrupt(const std::filesystem::path& path) {
    std::lock_guard lock(registry_mutex);
    registry().insert(path);
}

void forget_on_interrupt(const std::filesystem::path& path) {
    std::lock_guard lock(registry_mutex);
    registry().erase(path);
}

}  // namespace io
