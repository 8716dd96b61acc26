#!/usr/bin/env bash
# Screenshots for docs/screenshots/: the app solves the paper scene under Xvfb and saves the
# main window with each result tab. Needs xvfb (apt-get install xvfb xauth) and a build in
# ./build. Usage: tools/make-screenshots.sh [OUTPUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/screenshots}
xvfb-run -a -s "-screen 0 1600x1000x24" ./build/app/maxload --screenshots "$out" scenes/puma_tracked.json
ls -1 "$out"
