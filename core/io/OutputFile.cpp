#include "io/OutputFile.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace maxload {

namespace fs = std::filesystem;

namespace {
constexpr int kMaxLinks = 40; // the kernel's own limit (ELOOP)

std::runtime_error writeError(const std::string& path, const std::string& what, int err) {
    return std::runtime_error("cannot write '" + path + "': " + what +
                              (err != 0 ? std::string(": ") + std::strerror(err) : ""));
}

/// The umask, read without changing it (umask(2) can only be read by setting it, which would
/// race with another thread creating a file).
mode_t currentUmask() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind("Umask:", 0) == 0)
            return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
    return 022;
}

/// Writes all of `text` to `fd`; false with errno set on failure.
bool writeAll(int fd, const std::string& text) {
    const char* p = text.data();
    size_t left = text.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n, left -= static_cast<size_t>(n);
    }
    return true;
}

/// The link chain of `path` up to where it enters /proc or /dev/fd ("" if it never does).
std::string descriptorName(const std::string& path) {
    fs::path p = path;
    std::error_code ec;
    for (int links = 0; links <= kMaxLinks; ++links) {
        const std::string s = p.lexically_normal().string();
        if (s.rfind("/proc/", 0) == 0 || s.rfind("/dev/fd/", 0) == 0) return s;
        if (!fs::is_symlink(fs::symlink_status(p, ec))) return "";
        const fs::path to = fs::read_symlink(p, ec);
        if (ec) return "";
        p = to.is_absolute() ? to : p.parent_path() / to;
    }
    return "";
}

/// N if `name` is one of this process's own descriptors (/proc/self/fd/N, /proc/PID/fd/N,
/// /dev/fd/N), else -1.
int ownDescriptor(const std::string& name) {
    for (const std::string& prefix : {std::string("/proc/self/fd/"), std::string("/dev/fd/"),
                                      "/proc/" + std::to_string(::getpid()) + "/fd/"}) {
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string n = name.substr(prefix.size());
        if (!n.empty() && n.size() < 9 && n.find_first_not_of("0123456789") == std::string::npos)
            return std::stoi(n);
    }
    return -1;
}

/// A device, a FIFO or an open descriptor: written in place, as `>` would (opening a FIFO
/// waits for its reader). One of this process's own descriptors (/dev/stdout) is written
/// through that descriptor, so the text lands where the program's own output goes (a file it
/// was redirected to keeps what was printed before and after); another's is appended to.
void writeInPlace(const std::string& path, const std::string& text) {
    const int own = ownDescriptor(descriptorName(path));
    const int fd = own >= 0 ? own : ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw writeError(path, "cannot open it", errno);
    const bool ok = writeAll(fd, text);
    const int err = errno;
    if (own < 0) ::close(fd);
    if (!ok) throw writeError(path, "error while writing", err);
}

/// A regular or a new file: a temporary file in the target's folder, then rename.
void replaceAtomically(const std::string& shown, const std::string& target, const std::string& text,
                       const fs::file_status& st) {
    std::string tmp = target + ".tmp-maxload-XXXXXX";
    const int fd = ::mkstemp(tmp.data());
    if (fd < 0) throw writeError(shown, "cannot create a file beside it", errno);
    const mode_t mode =
        fs::exists(st) ? static_cast<mode_t>(st.permissions()) & 07777 : (0666 & ~currentUmask());
    const bool ok = ::fchmod(fd, mode) == 0 && writeAll(fd, text) && ::fsync(fd) == 0;
    const int err = errno;
    ::close(fd);
    if (!ok) {
        ::unlink(tmp.c_str());
        throw writeError(shown, "error while writing", err);
    }
    if (std::rename(tmp.c_str(), target.c_str()) != 0) {
        const int e = errno;
        ::unlink(tmp.c_str());
        throw writeError(shown, "cannot replace it", e);
    }
}
} // namespace

bool namesDescriptor(const std::string& path) {
    return !descriptorName(path).empty();
}

std::string outputTarget(const std::string& path) {
    fs::path p = path;
    std::error_code ec;
    for (int links = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++links) {
        if (links == kMaxLinks)
            throw std::runtime_error("cannot write '" + path + "': too many symbolic links");
        const fs::path to = fs::read_symlink(p, ec);
        if (ec) throw writeError(path, "cannot read the link", ec.value());
        p = to.is_absolute() ? to : p.parent_path() / to;
    }
    return p.string();
}

std::string outputPathProblem(const std::string& path) {
    // the kind of file the name stands for, asked of the kernel: it follows every link,
    // /proc's links to pipes and terminals (/dev/stdout) too, which a path cannot resolve
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (fs::is_directory(st)) return "is a directory, not a file";
    if (fs::exists(st) && (!fs::is_regular_file(st) || namesDescriptor(path)))
        return ::access(path.c_str(), W_OK) == 0
                   ? ""
                   : std::string("cannot write to it: ") + std::strerror(errno);
    std::string target;
    try {
        target = outputTarget(path);
    } catch (const std::exception&) {
        return "too many symbolic links";
    }
    const fs::path parent = fs::path(target).parent_path();
    if (!parent.empty() && !fs::is_directory(fs::status(parent, ec)))
        return "the folder '" + parent.string() + "' does not exist";
    // the temporary file the write will use, created and removed again
    std::string probe = target + ".tmp-maxload-XXXXXX";
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) return std::string("cannot write a file there: ") + std::strerror(errno);
    ::close(fd);
    ::unlink(probe.c_str());
    if (fs::exists(st) && ::access(target.c_str(), W_OK) != 0)
        return std::string("cannot replace it: ") + std::strerror(errno);
    return "";
}

void writeOutputFile(const std::string& path, const std::string& text) {
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec); // as outputPathProblem asks it
    if (fs::is_directory(st)) throw writeError(path, "it is a directory", 0);
    if (fs::exists(st) && (!fs::is_regular_file(st) || namesDescriptor(path))) {
        writeInPlace(path, text);
        return;
    }
    const std::string target = outputTarget(path);
    if (fs::exists(st) && ::access(target.c_str(), W_OK) != 0)
        throw writeError(path, "cannot replace it", errno); // as `>` refuses a read-only file
    replaceAtomically(path, target, text, st);
}

} // namespace maxload
