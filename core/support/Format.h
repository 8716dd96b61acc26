#pragma once
// Numbers into text, one way for the whole engine: the report, the messages of the scene
// loader and the solver, the CSV.

#include <string>

namespace maxload {

/// printf into a std::string.
std::string formatted(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// v with `significant` significant digits, as %g writes it ("inf", "-inf", "nan" where it is
/// not finite); 17 digits read back as the same double.
std::string numberText(double v, int significant);

} // namespace maxload
