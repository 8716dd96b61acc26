#pragma once
// Scene numbers may be written as arithmetic on literals and pi ("2*pi/5", "-3*pi/4"), so that
// angles are exact and readable. Grammar: expr = term {(+|-) term}; term = factor {(*|/)
// factor}; factor = (+|-) factor | number | pi | ( expr ).

#include <optional>
#include <string>

namespace maxload {

/// The value, or nullopt with `error` set to what is wrong.
std::optional<double> evaluateExpression(const std::string& text, std::string* error = nullptr);

} // namespace maxload
