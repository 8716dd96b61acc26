#!/usr/bin/env bash
# The libFuzzer targets of the scene reader, the URDF importer, its mesh reader and the
# expression evaluator (fuzz/), built with
# clang + AddressSanitizer + UndefinedBehaviorSanitizer, each run for a bounded time.
#
#   tools/fuzz.sh [--time SECONDS] [--build-dir DIR] [--jobs N] [TARGET ...]
#
# TARGET: fuzz_scene, fuzz_urdf, fuzz_expression, fuzz_mesh (default: all). --time is per target (default
# 600). Seeds: scenes/*.json, scenes/*.urdf (and ../shared/robots/*.urdf where that folder is)
# and fuzz/corpus/expression and mesh; the regressions in fuzz/regressions/ are
# replayed first. A crash, a leak or undefined behaviour ends the run with a non-zero status
# and leaves the input in DIR/artifacts/ (add it to fuzz/regressions/TARGET/ once fixed).
# Exit 77 (skipped) when clang or libFuzzer is not installed.
set -euo pipefail
shopt -s nullglob
root=$(cd "$(dirname "$0")/.." && pwd)
time=600
build="$root/build/fuzz"
jobs=1
targets=()
while [ $# -gt 0 ]; do
    case "$1" in
    --time) time="$2"; shift 2 ;;
    --build-dir) build="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
    esac
done
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_scene fuzz_urdf fuzz_expression fuzz_mesh)
case "$time" in ''|*[!0-9]*) echo "fuzz.sh: --time needs whole seconds, got '$time'" >&2; exit 2 ;; esac

cxx=$(command -v clang++ || true)
if [ -z "$cxx" ]; then
    echo "fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev): skipped" >&2
    exit 77
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, long) { return 0; }' |
    "$cxx" -x c++ -fsanitize=fuzzer -o /dev/null - 2>/dev/null; then
    echo "fuzz.sh: $cxx cannot link libFuzzer (apt-get install libclang-rt-14-dev): skipped" >&2
    exit 77
fi

mkdir -p "$build"
if ! { cmake -S "$root/fuzz" -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo &&
    cmake --build "$build" -j2 --target "${targets[@]}"; } >"$build/build.log" 2>&1; then
    echo "fuzz.sh: the build failed:" >&2
    tail -40 "$build/build.log" >&2
    exit 1
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:symbolize=1
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp" # urdfdom's own leaks (fuzz/lsan.supp)
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p "$build/artifacts"
status=0
for t in "${targets[@]}"; do
    corpus="$build/corpus/$t"
    mkdir -p "$corpus"
    seeds=()
    extra=()
    case "$t" in
    fuzz_scene) seeds=("$root"/scenes/*.json); extra=(-dict="$root/fuzz/scene.dict" -max_len=131072) ;;
    fuzz_urdf) seeds=("$root"/scenes/*.urdf "$root"/../shared/robots/*.urdf)
        extra=(-dict="$root/fuzz/urdf.dict" -max_len=65536) ;;
    fuzz_expression) seeds=("$root"/fuzz/corpus/expression/*); extra=(-max_len=4096) ;;
    fuzz_mesh) seeds=("$root"/fuzz/corpus/mesh/*); extra=(-max_len=65536) ;;
    *) echo "fuzz.sh: unknown target '$t'" >&2; exit 2 ;;
    esac
    cp -n "${seeds[@]}" "$corpus"/
    # the findings of earlier runs first: each must now pass
    regressions=("$root/fuzz/regressions/$t"/*)
    if [ ${#regressions[@]} -gt 0 ]; then
        "$build/$t" "${regressions[@]}" >"$build/$t.regressions.log" 2>&1 ||
            { echo "fuzz.sh: $t: a regression input fails again (see $build/$t.regressions.log)" >&2; status=1; continue; }
    fi
    # parallel jobs write their logs as fuzz-N.log in the working directory
    [ "$jobs" -gt 1 ] && extra+=(-jobs="$jobs" -workers="$jobs")
    rm -f "$build"/fuzz-*.log
    echo "fuzz.sh: $t for $time s ($jobs job(s)), corpus $corpus"
    if (cd "$build" && "$build/$t" "$corpus" -max_total_time="$time" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" \
        "${extra[@]}" >"$build/$t.log" 2>&1); then
        logs=("$build/$t.log" "$build"/fuzz-*.log)
        runs=$(awk '/stat::number_of_executed_units/ {s += $2} END {print s + 0}' "${logs[@]}")
        cov=$(awk 'match($0, /cov: [0-9]+/) {c = substr($0, RSTART, RLENGTH)} END {print c}' "${logs[@]}")
        echo "fuzz.sh: $t: no crash, leak or undefined behaviour in $runs runs ($cov edges)"
    else
        echo "fuzz.sh: $t FAILED (log: $build/$t.log, inputs: $build/artifacts/)" >&2
        tail -40 "$build/$t.log" >&2
        status=1
    fi
done
exit $status
