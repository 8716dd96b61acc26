#include "io/InputFile.h"

#include <filesystem>
#include <fstream>

namespace maxload {

BoundedRead readBoundedFile(const std::string& path, size_t maxBytes) {
    using P = BoundedRead::Problem;
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) return {P::Missing, {}};
    if (std::filesystem::is_directory(st)) return {P::Directory, {}};
    if (!std::filesystem::is_regular_file(st)) return {P::NotRegular, {}};
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > maxBytes) return {P::TooLarge, {}};
    std::ifstream in(path, std::ios::binary);
    if (!in) return {P::Unreadable, {}};
    BoundedRead r;
    r.text.reserve(ec ? 0 : static_cast<size_t>(size) + 1);
    char chunk[64 * 1024];
    while (in && r.text.size() <= maxBytes) {
        in.read(chunk, sizeof chunk);
        r.text.append(chunk, static_cast<size_t>(in.gcount()));
    }
    if (in.bad()) return {P::Unreadable, {}};
    if (r.text.size() > maxBytes) return {P::TooLarge, {}};
    return r;
}

} // namespace maxload
