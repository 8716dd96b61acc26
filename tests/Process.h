#pragma once
// A child process for the CLI tests, with no Qt: started with posix_spawn, its standard output
// and error read through pipes, waited for with a timeout, signalled.

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <poll.h>
#include <spawn.h>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace maxload::test {

class ChildProcess {
public:
    /// Starts argv[0] (a path) with the arguments argv[1...]; throws if it cannot.
    explicit ChildProcess(const std::vector<std::string>& argv) {
        int out[2], err[2];
        if (::pipe(out) != 0 || ::pipe(err) != 0) throw std::runtime_error("pipe failed");
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_adddup2(&actions, out[1], 1);
        posix_spawn_file_actions_adddup2(&actions, err[1], 2);
        for (int fd : {out[0], out[1], err[0], err[1]})
            posix_spawn_file_actions_addclose(&actions, fd);
        std::vector<char*> args;
        for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        const int rc = ::posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        ::close(out[1]);
        ::close(err[1]);
        out_ = out[0], err_ = err[0];
        if (rc != 0) {
            closePipes();
            throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
        }
    }
    ~ChildProcess() {
        if (!finished_) {
            ::kill(pid_, SIGKILL);
            ::waitpid(pid_, nullptr, 0);
        }
        closePipes();
    }
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    /// Reads its output until `until` returns true, it closes its pipes or `seconds` pass.
    /// Returns whether `until` came true.
    template <class Until> bool readUntil(double seconds, Until until) {
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (!until()) {
            const double left =
                std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
            if (left <= 0 || (out_ < 0 && err_ < 0)) return until();
            pollOnce(left);
        }
        return true;
    }
    /// Waits up to `seconds` for it to end, reading its output. Returns whether it ended.
    bool wait(double seconds) {
        readUntil(seconds, [&] { return out_ < 0 && err_ < 0; });
        if (out_ >= 0 || err_ >= 0) return false;
        // the pipes closed: it has ended, or is about to
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (!finished_) {
            int status = 0;
            const pid_t r = ::waitpid(pid_, &status, WNOHANG);
            if (r == pid_) {
                finished_ = true;
                normalExit_ = WIFEXITED(status);
                exitCode_ = normalExit_ ? WEXITSTATUS(status) : -1;
            } else if (std::chrono::steady_clock::now() > end)
                return false;
            else
                ::usleep(1000);
        }
        return true;
    }
    void signal(int sig) { ::kill(pid_, sig); }

    bool normalExit() const { return finished_ && normalExit_; }
    /// Its exit status; -1 while it runs or if a signal ended it.
    int exitCode() const { return finished_ ? exitCode_ : -1; }
    const std::string& out() const { return outText_; }
    const std::string& err() const { return errText_; }

private:
    void pollOnce(double seconds) {
        pollfd fds[2];
        int n = 0;
        if (out_ >= 0) fds[n++] = {out_, POLLIN, 0};
        if (err_ >= 0) fds[n++] = {err_, POLLIN, 0};
        if (::poll(fds, static_cast<nfds_t>(n), static_cast<int>(seconds * 1000) + 1) <= 0) return;
        for (int k = 0; k < n; ++k)
            if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) drain(fds[k].fd);
    }
    void drain(int fd) {
        char buf[65536];
        const ssize_t got = ::read(fd, buf, sizeof buf);
        if (got < 0 && errno == EINTR) return;
        std::string& text = fd == out_ ? outText_ : errText_;
        if (got > 0) {
            text.append(buf, static_cast<size_t>(got));
            return;
        }
        ::close(fd); // end of file
        (fd == out_ ? out_ : err_) = -1;
    }
    void closePipes() {
        for (int* fd : {&out_, &err_})
            if (*fd >= 0) ::close(*fd), *fd = -1;
    }

    pid_t pid_ = -1;
    int out_ = -1, err_ = -1;
    std::string outText_, errText_;
    bool finished_ = false, normalExit_ = false;
    int exitCode_ = -1;
};

} // namespace maxload::test
