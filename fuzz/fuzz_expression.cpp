// libFuzzer target: any bytes as a scene expression ("2*pi/5"). The evaluator must return a
// finite number or an error text, never throw, crash or recurse without bound.

#include "scene/Expression.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    std::string why;
    const auto v = maxload::evaluateExpression(text, &why);
    if (v && !std::isfinite(*v)) std::abort();
    if (!v && why.empty()) std::abort(); // every refusal says why
    return 0;
}
