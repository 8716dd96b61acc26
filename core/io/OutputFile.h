#pragma once
// Writing a result where the user named it. A file must end whole or not at all, so a regular
// file is replaced atomically: the text goes to a temporary file beside it, then a rename puts
// it in place (a reader never sees half a file, a failed write leaves the old one). But the
// rename replaces whatever the name is, so the name is first resolved as a shell's `>` would:
//  - a symbolic link is followed to its target (the link stays, the target gets the text);
//  - a character device, a FIFO or an open descriptor (/dev/null, a named pipe, /dev/stdout,
//    /dev/fd/N, /proc/self/fd/N, even when it is a file) is written in place, appended;
//  - a regular file keeps its permissions; a new one gets 0666 less the umask.

#include <string>

namespace maxload {

/// Where the text for `path` goes: the path with every symbolic link on its last component
/// followed (relative links against their own folder). Throws std::runtime_error for a link
/// loop (more than 40 links).
std::string outputTarget(const std::string& path);

/// Whether `path` names an open descriptor (/dev/stdout, /dev/fd/N, /proc/PID/fd/N, or a link
/// to one): those are written in place, never replaced.
bool namesDescriptor(const std::string& path);

/// Before any work: whether `path` can take an output, as writeOutputFile would write it.
/// Returns an empty string if it can, else the reason ("is a directory", "the folder 'x' does
/// not exist", "cannot write a file there: Permission denied").
std::string outputPathProblem(const std::string& path);

/// Writes `text` to `path` as the header says; throws std::runtime_error with the path and the
/// system's reason.
void writeOutputFile(const std::string& path, const std::string& text);

} // namespace maxload
