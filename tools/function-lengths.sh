#!/usr/bin/env bash
# Function lengths in C++ sources, for the "no function above about 80 lines in core" rule.
#
# Usage: tools/function-lengths.sh [--over N] [PATH ...]     (default: --over 80 core)
#
# Prints every function longer than N lines, longest first, as "LINES  FILE:LINE  NAME", then
# one summary line: how many function bodies were found and how many exceed 50, 80 and 100
# lines. A function's length runs from the line its declarator starts on to its closing brace,
# both included, so comments and blank lines inside count; lambdas and local classes count as
# part of the function around them. Needs only bash, find and awk (POSIX awk, no gawk
# extensions), so anyone can rerun it on a fresh Debian.
#
# How it reads C++ (a brace matcher, not a parser): comments, string and character literals and
# preprocessor lines are blanked first; a "{" outside any function opens a function body when the
# text since the previous ";", "{" or "}" ends in ")" (optionally followed by const, noexcept,
# override, final, a trailing return type or a constructor's initializer list) and does not start
# with a control keyword. Raw string literals and macros that expand to braces are not handled;
# the project uses neither in function headers.
set -euo pipefail

over=80
paths=()
while [ $# -gt 0 ]; do
    case "$1" in
    --over)
        [ $# -ge 2 ] || { echo "function-lengths: --over needs a number" >&2; exit 2; }
        case "$2" in '' | *[!0-9]*) echo "function-lengths: --over needs a number, got '$2'" >&2; exit 2 ;; esac
        over=$2
        shift 2
        ;;
    -h | --help)
        sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
        exit 0
        ;;
    *)
        paths+=("$1")
        shift
        ;;
    esac
done
cd "$(dirname "$0")/.."
[ ${#paths[@]} -gt 0 ] || paths=(core)
for p in "${paths[@]}"; do
    [ -e "$p" ] || { echo "function-lengths: no such file or directory: $p" >&2; exit 2; }
done

find "${paths[@]}" -type f \( -name '*.cpp' -o -name '*.h' -o -name '*.hpp' -o -name '*.hxx' \) |
    LC_ALL=C sort |
    while IFS= read -r f; do
        awk -v file="$f" '
        # Blank comments, literals and preprocessor lines of one physical line, keeping the
        # block-comment state across lines.
        function clean(s,    out, i, c, n, q) {
            out = ""
            n = length(s)
            i = 1
            if (!inBlock && s ~ /^[ \t]*#/) { cont = (s ~ /\\$/); return "" }
            if (cont) { cont = (s ~ /\\$/); return "" }
            while (i <= n) {
                c = substr(s, i, 1)
                if (inBlock) {
                    if (substr(s, i, 2) == "*/") { inBlock = 0; i += 2 } else i++
                    continue
                }
                if (substr(s, i, 2) == "//") break
                if (substr(s, i, 2) == "/*") { inBlock = 1; i += 2; continue }
                if (c == "\"" || c == "\047") {
                    q = c
                    i++
                    while (i <= n && substr(s, i, 1) != q) {
                        if (substr(s, i, 1) == "\\") i++
                        i++
                    }
                    i++
                    out = out q q
                    continue
                }
                out = out c
                i++
            }
            return out
        }
        function isFunctionHeader(h,    t) {
            t = h
            gsub(/[ \t\n]+/, " ", t)
            sub(/^ /, "", t)
            sub(/ $/, "", t)
            if (t ~ /^(if|for|while|switch|catch|do|else|return|namespace|class|struct|union|enum)( |\(|$)/) return 0
            if (t ~ /^(extern|template ?<[^()]*> ?(class|struct))/ && t !~ /\)/) return 0
            # a constructor initializer list: cut it at the ")" it follows
            if (t ~ /\) ?: ?[A-Za-z_]/) sub(/\) ?: ?[A-Za-z_].*$/, ")", t)
            # trailing qualifiers and return type
            while (t ~ / ?(const|noexcept|override|final|mutable|&|&&)$/)
                sub(/ ?(const|noexcept|override|final|mutable|&|&&)$/, "", t)
            sub(/ ?-> ?[^()]*$/, "", t)
            if (t !~ /\)$/) return 0
            if (t ~ /= ?\[/ || t ~ /^\[/) return 1 # a lambda at namespace scope
            return t ~ /[A-Za-z_0-9>~=!+*\/%^&|<-]\(/ || t ~ /operator ?\(\) ?\(/
        }
        function nameOf(h,    t, k) {
            t = h
            gsub(/[ \t\n]+/, " ", t)
            k = index(t, "(")
            if (t ~ /operator ?\(\) ?\(/) k = index(t, "operator") + 10
            t = substr(t, 1, k - 1)
            sub(/ $/, "", t)
            n = split(t, parts, " ")
            return n > 0 ? parts[n] : "?"
        }
        {
            line = clean($0)
            for (i = 1; i <= length(line); i++) {
                c = substr(line, i, 1)
                if (c == "{") {
                    if (funcDepth == 0 && isFunctionHeader(header)) {
                        funcDepth = depth + 1
                        funcStart = headerLine ? headerLine : NR
                        funcName = nameOf(header)
                    }
                    depth++
                    header = ""
                    headerLine = 0
                } else if (c == "}") {
                    if (funcDepth > 0 && depth == funcDepth) {
                        printf "%d\t%s:%d\t%s\n", NR - funcStart + 1, file, funcStart, funcName
                        funcDepth = 0
                    }
                    depth--
                    header = ""
                    headerLine = 0
                } else if (c == ";") {
                    header = ""
                    headerLine = 0
                } else {
                    if (headerLine == 0 && c !~ /[ \t]/) headerLine = NR
                    header = header c
                }
            }
            header = header "\n"
        }' "$f"
    done |
    LC_ALL=C sort -t "$(printf '\t')" -k1,1nr -k2,2 |
    awk -F '\t' -v over="$over" '
        { n++; if ($1 > 50) a++; if ($1 > 80) b++; if ($1 > 100) c++
          if ($1 > over) printf "%5d  %s  %s\n", $1, $2, $3 }
        END { printf "functions: %d; over 50 lines: %d, over 80: %d, over 100: %d\n", n, a, b, c }'
