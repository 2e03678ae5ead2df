#!/usr/bin/env bash
# Installs soro from the build tree into a temporary prefix, then builds the example plugin as a
# separate project with find_package(soro), and checks that the result loads in a scene.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/examples/plugin" -B "$work/plugin" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log"
cmake --build "$work/plugin" > "$work/build.log"
test -f "$work/plugin/libsoro_example_plugin.so"
# The installed soro command runs the example scene with the plugin built out of tree.
LD_LIBRARY_PATH="$work/prefix/lib" "$work/prefix/bin/soro" check "$source_dir/examples/plugin/damped_pendulum.xml" \
    --plugin-path "$work/plugin"
# The controller plugin the same way; its scene's RequiredPlugin path pointed at the out-of-tree build.
cmake -S "$source_dir/examples/controller_plugin" -B "$work/pi" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure-pi.log"
cmake --build "$work/pi" > "$work/build-pi.log"
test -f "$work/pi/libsoro_pi_controller.so"
LD_LIBRARY_PATH="$work/prefix/lib" "$work/prefix/bin/soro" run "$source_dir/examples/controller_plugin/pi_beam.xml" --samples 20 \
    --quiet --output "$work/pi-out" --set "soro_pi_controller.path=$work/pi/libsoro_pi_controller.so"
test -s "$work/pi-out/control.csv"
# The installed soro writes its viewer pages from the installed scripts (share/soro/viewer), not
# from the build tree's: a marker added to the installed viewer.js shows up in the page.
test -f "$work/prefix/share/soro/viewer/three.min.js"
echo "// soro-installed-viewer-marker" >> "$work/prefix/share/soro/viewer/viewer.js"
LD_LIBRARY_PATH="$work/prefix/lib" "$work/prefix/bin/soro" run "$source_dir/examples/controller_plugin/pi_beam.xml" --samples 3 \
    --quiet --view --output "$work/view-out" --set "soro_pi_controller.path=$work/pi/libsoro_pi_controller.so" > /dev/null
grep -q "soro-installed-viewer-marker" "$work/view-out/view.html"
echo "installed soro found by find_package(soro); example plugin and controller plugin built and loaded; viewer from share/soro/viewer"
