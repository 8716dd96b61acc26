#include "support/Format.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace maxload {

std::string formatted(const char* format, ...) {
    va_list args, again;
    va_start(args, format);
    va_copy(again, args);
    const int size = std::vsnprintf(nullptr, 0, format, args);
    va_end(args);
    std::string out(size > 0 ? static_cast<size_t>(size) : 0, '\0');
    if (size > 0) std::vsnprintf(out.data(), out.size() + 1, format, again);
    va_end(again);
    return out;
}

std::string numberText(double v, int significant) {
    if (std::isnan(v)) return "nan";
    return formatted("%.*g", significant, v);
}

} // namespace maxload
