#!/usr/bin/env bash
# Screenshots for docs/screenshots/: the app solves the paper scene under Xvfb and saves the
# main window with each result tab (main-window-*.png), its Task, Motors, Redundancy, Links and Base editors
# (main-window-editor-*.png), the summary with a check explained (main-window-summary-help.png),
# a duration sweep and a sweep of the
# torque reserve; then the crate scene, of which the 3D
# view (optimal, and the initial trajectory inside the crate), the Clearance tab, the Torques tab
# with its active-set strips and the inspector on a rejected LP are kept (obstacle-scene-*.png), the paper's method's Closed loop tab (paper-method-closed-loop.png),
# the tip-over scene's Stability tab, Motors and Base editors and 3D view without its rows (wheeled-*.png),
# the Obstacles editor on the paper scene before a solve (obstacle-editor-preview.png), and
# presentation mode (presentation-mode.png). Needs xvfb (apt-get install xvfb xauth) and a build in ./build
# (its tools/maxload-screenshots and tests/tst_robotview).
# Usage: tools/make-screenshots.sh [OUTPUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/screenshots}
mkdir -p "$out"
run() { xvfb-run -a -s "-screen 0 1600x1000x24" ./build/tools/maxload-screenshots "$@"; }
run "$out" --reserve-sweep scenes/puma_tracked.json
# File > Import URDF's dialog on the paper's robot as a URDF
run "$out" --prefix main-window --import-dialog scenes/puma_tracked.urdf
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run "$tmp" --prefix obstacle-scene scenes/puma_tracked_obstacle.json
for tab in robot-3d robot-3d-initial clearance torques; do
    cp "$tmp/obstacle-scene-$tab.png" "$out/"
done
# Solve > Step, three times: the summary says what LP 3 did
run "$out" --prefix main-window --step 3 scenes/puma_tracked.json
# the iteration inspector: LP 4's candidate beside the result on the Joints tab and in 3D
run "$out" --prefix main-window --inspect 4 scenes/puma_tracked.json
# two runs compared: the default scene, then theta1's K1 raised by 10 %
run "$out" --prefix main-window --compare joints.theta1.motor.K1=33 scenes/puma_tracked.json
# on the crate scene, LP 28, rejected, beside the trajectory it was linearized about
run "$tmp" --prefix obstacle-scene --inspect 28 scenes/puma_tracked_obstacle.json
cp "$tmp/obstacle-scene-iteration-inspector.png" "$out/obstacle-scene-inspector-rejected.png"
# the Why this load tab: the default scene refined, its sensitivities, one bar's what-if
python3 -c "import json,sys; j=json.load(open('scenes/puma_tracked.json')); j['solver']['refine']='ipopt'; json.dump(j, open(sys.argv[1], 'w'), indent=2)" "$tmp/refined.json"
run "$out" --prefix main-window --why "$tmp/refined.json"
# the crate scene with its links' STL meshes, drawn as their hulls
run "$tmp" --prefix mesh-scene scenes/puma_tracked_obstacle_meshes.json
cp "$tmp/mesh-scene-robot-3d.png" "$out/"
rm -f "$out/main-window-clearance.png" # the paper scene has no geometry
rm -f "$out/main-window-editor-base.png" # a rail without a polygon: the wheeled one is kept
rm -f "$out/main-window-stability.png"   # (the same)
# a dark desktop: the app and its charts follow the palette
run "$tmp" --prefix dark --dark scenes/puma_tracked.json
cp "$tmp/dark-editor-motors.png" "$out/dark-palette.png"
# the paper's method: its Closed loop tab, not executable
run "$tmp" --prefix paper-method scenes/puma_tracked_paper.json
cp "$tmp/paper-method-closed-loop.png" "$out/"
# the wheeled base on the tip-over scene: its Stability tab and the wheels in the Motors editor
run "$tmp" --prefix wheeled scenes/puma_diffdrive_tipover.json
cp "$tmp/wheeled-stability.png" "$out/"
cp "$tmp/wheeled-editor-motors.png" "$out/wheeled-motors.png"
cp "$tmp/wheeled-editor-base.png" "$out/wheeled-base-editor.png"
# and without its stability rows: in 3D the ZMP's trace leaves the support polygon (red)
sed 's/"enabled": true/"enabled": false/' scenes/puma_diffdrive_tipover.json >"$tmp/tips.json"
run "$tmp" --prefix tips "$tmp/tips.json"
cp "$tmp/tips-robot-3d.png" "$out/wheeled-robot-3d-tips.png"
# the Obstacles editor: a box added to the paper scene, in 3D before any solve (a view test)
MAXLOAD_SCREENSHOT_EDITOR="$out/obstacle-editor-preview.png" LIBGL_ALWAYS_SOFTWARE=1 \
    xvfb-run -a -s "-screen 0 1600x1000x24" ./build/tests/tst_robotview \
    mainWindowViewFollowsObstacleEdits >/dev/null
# View > Present: the robot and the theta1 torque chart full screen, a step explained in large type
MAXLOAD_SCREENSHOT_PRESENT="$out/presentation-mode.png" LIBGL_ALWAYS_SOFTWARE=1 \
    xvfb-run -a -s "-screen 0 1600x1000x24" ./build/tests/tst_robotview \
    presentationWithTheRobot >/dev/null
ls -1 "$out"
