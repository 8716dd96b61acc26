#pragma once
// Reading a file a user names (a scene, a URDF): regular files only, asked before opening
// (opening a FIFO blocks until a writer comes, a device such as /dev/zero never ends), and at
// most a bound of bytes, read in chunks by the size the file has, so that a file that grows
// while it is read is still cut at the bound and a small file costs its size, not the bound.

#include <cstddef>
#include <string>

namespace maxload {

struct BoundedRead {
    enum class Problem { None, Missing, Directory, NotRegular, TooLarge, Unreadable };
    Problem problem = Problem::None;
    std::string text; ///< the bytes (Problem::None)
};
BoundedRead readBoundedFile(const std::string& path, size_t maxBytes);

} // namespace maxload
