#!/usr/bin/env bash
# Build the ROS interface packages under interfaces/ (tf2_msgs) into a venv that has no ROS
# install, with the rosidl generators and ament_cmake of its ros-jazzy-* wheels.
#   interfaces/build_interfaces.sh VENV
# Idempotent: a package whose sources are unchanged since its last build is skipped. On a ROS 2
# Jazzy install none of this runs: tf2_msgs comes from the distribution (package.xml).
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
VENV=$(cd "${1:?usage: build_interfaces.sh VENV}" && pwd)
fail() { echo "setup: FAILED: $*" >&2; exit 1; }

command -v cmake >/dev/null || fail "building ROS interfaces needs cmake (apt-get install cmake)"
command -v cc >/dev/null || command -v gcc >/dev/null || fail "building ROS interfaces needs a C compiler (apt-get install gcc g++)"
export PATH="$VENV/bin:$PATH" AMENT_PREFIX_PATH="$VENV" CMAKE_PREFIX_PATH="$VENV"
export LD_LIBRARY_PATH="$VENV/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

for src in "$HERE"/*/; do
  [ -f "$src/package.xml" ] || continue
  name=$(basename "$src")
  stamp="$VENV/.interface-$name"
  hash=$(cd "$src" && find . -type f | LC_ALL=C sort | xargs cat | sha256sum | cut -c1-16)
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$hash" ] \
      && "$VENV/bin/python" -c "import $name.msg" 2>/dev/null; then
    continue
  fi
  build="$VENV/.build/$name"
  log="$VENV/.build/$name.log"
  rm -rf "$build" && mkdir -p "$build"
  echo "setup: building the ROS interface package $name (rosidl, cmake) into $VENV"
  { cmake -S "$src" -B "$build" -DCMAKE_INSTALL_PREFIX="$VENV" -DCMAKE_PREFIX_PATH="$VENV" \
        -DPython3_EXECUTABLE="$VENV/bin/python" -DBUILD_TESTING=OFF \
      && cmake --build "$build" -j "$(nproc 2>/dev/null || echo 2)" \
      && cmake --install "$build"; } > "$log" 2>&1 \
    || { tail -25 "$log" >&2; fail "building $name (the whole log: $log)"; }
  "$VENV/bin/python" -c "import $name.msg" || fail "$name was built but does not import (see $log)"
  echo "$hash" > "$stamp"
done
