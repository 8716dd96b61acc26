#!/usr/bin/env bash
# Every shared library the given programs link (their NEEDED entries, the C and C++ runtimes
# aside) has a paragraph in packaging/copyright: a new dependency cannot ship without its
# license. Usage: tools/check-copyright.sh PROGRAM...
set -euo pipefail
copyright="$(dirname "$0")/../packaging/copyright"
missing=0
for program in "$@"; do
    for lib in $(readelf -d "$program" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
        case "$lib" in
            libc.so.*|libm.so.*|libstdc++.so.*|libgcc_s.so.*|ld-linux*) continue ;;
        esac
        stem="${lib%%.so*}"
        if ! grep -q "/${stem}\.so" "$copyright"; then
            echo "$program links $lib, which packaging/copyright does not list"
            missing=1
        fi
    done
done
[ "$missing" = 0 ] && echo "packaging/copyright lists every library of: $*"
exit "$missing"
