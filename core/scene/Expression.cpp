#include "scene/Expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace maxload {

namespace {
struct Parser {
    const std::string& s;
    size_t i = 0;
    std::string err;
    int depth = 0; ///< nesting of unary signs and parentheses, bounded to keep the stack safe

    void skip() {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    }
    bool fail(const std::string& what) {
        if (err.empty()) err = what + " at position " + std::to_string(i + 1);
        return false;
    }
    bool expr(double& v) {
        if (!term(v)) return false;
        for (;;) {
            skip();
            if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
                const char op = s[i++];
                double r;
                if (!term(r)) return false;
                v = op == '+' ? v + r : v - r;
            } else {
                return true;
            }
        }
    }
    bool term(double& v) {
        if (!factor(v)) return false;
        for (;;) {
            skip();
            if (i < s.size() && (s[i] == '*' || s[i] == '/')) {
                const char op = s[i++];
                double r;
                if (!factor(r)) return false;
                if (op == '/' && r == 0.0) return fail("division by zero");
                v = op == '*' ? v * r : v / r;
            } else {
                return true;
            }
        }
    }
    bool factor(double& v) {
        skip();
        if (i >= s.size()) return fail("unexpected end");
        if (++depth > 200) return fail("expression nested too deeply");
        struct Leave {
            int& d;
            ~Leave() { --d; }
        } leave{depth};
        if (s[i] == '+' || s[i] == '-') {
            const bool neg = s[i++] == '-';
            if (!factor(v)) return false;
            if (neg) v = -v;
            return true;
        }
        if (s[i] == '(') {
            ++i;
            if (!expr(v)) return false;
            skip();
            if (i >= s.size() || s[i] != ')') return fail("missing ')'");
            ++i;
            return true;
        }
        if (s.compare(i, 2, "pi") == 0) {
            i += 2;
            v = std::numbers::pi;
            return true;
        }
        if (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.') {
            const char* begin = s.c_str() + i;
            char* end = nullptr;
            v = std::strtod(begin, &end);
            if (end == begin) return fail("bad number");
            i += static_cast<size_t>(end - begin);
            return true;
        }
        return fail(std::string("unexpected '") + s[i] + "'");
    }
};
} // namespace

std::optional<double> evaluateExpression(const std::string& text, std::string* error) {
    Parser p{text, 0, {}, 0};
    double v = 0.0;
    if (!p.expr(v)) {
        if (error) *error = p.err;
        return std::nullopt;
    }
    p.skip();
    if (p.i != text.size()) {
        p.fail(std::string("unexpected '") + text[p.i] + "'");
        if (error) *error = p.err;
        return std::nullopt;
    }
    if (!std::isfinite(v)) {
        if (error) *error = "value is not finite";
        return std::nullopt;
    }
    return v;
}

} // namespace maxload
