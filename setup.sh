#!/usr/bin/env bash
# Set up everything this project needs, then run its main job (guidance-launch demo).
#   ./setup.sh            set up (idempotent; quick when done) and run the demo
#   ./setup.sh --no-demo  set up only
set -euo pipefail
cd "$(dirname "$0")"
ROOT=$(pwd)
VENV="$ROOT/.venv"
STAMP="$VENV/.setup-done"
RUN_DEMO=1
QUIET=0
for arg in "$@"; do
  case "$arg" in
    --no-demo) RUN_DEMO=0 ;;
    --quiet) QUIET=1 ;;
    -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option $arg" >&2; exit 2 ;;
  esac
done
say() { [ "$QUIET" = 1 ] || echo "setup: $*"; }
fail() { echo "setup: FAILED: $*" >&2; exit 1; }

# 1. Debian libraries: libusb for open3d, OpenNI2 for the depth bridge, espeak-ng for speech,
#    cmake and a C/C++ compiler to build tf2_msgs (step 3).
DEBS=(libusb-1.0-0 libopenni2-0 libopenni2-dev espeak-ng cmake g++)
missing=()
for pkg in "${DEBS[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
done
if [ ${#missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${missing[*]}"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq >/dev/null || fail "apt-get update (needs root or sudo and Debian's package mirror)"
  $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null || fail "apt-get install ${missing[*]}"
fi

# 2. The venv with pinned wheels and this package (editable, so a clone's edits take effect).
HASH=$(cat requirements.txt setup.py package.xml | sha256sum | cut -c1-16)
if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$HASH" ] && [ -x "$VENV/bin/guidance-launch" ]; then
  say "venv up to date ($VENV)"
else
  PY=${PYTHON:-python3}
  "$PY" -c 'import sys; sys.exit(sys.version_info < (3, 10))' || fail "$PY is older than Python 3.10"
  [ -x "$VENV/bin/python" ] || { say "creating $VENV"; "$PY" -m venv "$VENV" || fail "python3 -m venv"; }
  say "installing pinned wheels (requirements.txt)"
  "$VENV/bin/pip" install -q --disable-pip-version-check -r requirements.txt 2>&1 | grep -v '^WARNING: Location' || true
  "$VENV/bin/python" -c 'import rclpy, cv2, open3d, rosbags, numpy; cv2.ximgproc' \
    || fail "the venv's packages do not import (see above)"
  say "installing guidance_nodes (editable)"
  "$VENV/bin/pip" install -q --disable-pip-version-check --no-deps --no-build-isolation -e . 2>&1 \
    | grep -v '^WARNING: Location' || true
  [ -x "$VENV/bin/guidance-launch" ] || fail "pip install -e . did not create .venv/bin/guidance-launch"
  echo "$HASH" > "$STAMP"
  say "venv ready: $VENV"
fi

# 3. ROS interfaces that have no wheel (tf2_msgs for /tf and /tf_static), built with the venv's
#    rosidl generators; skipped when built already from the same sources.
interfaces/build_interfaces.sh "$VENV"
"$VENV/bin/python" -c 'from rclpy.serialization import serialize_message; from tf2_msgs.msg import TFMessage
serialize_message(TFMessage())' || fail "tf2_msgs does not import or serialize in $VENV"

if [ "$RUN_DEMO" = 1 ]; then
  say "running the demo: guidance-launch demo"
  exec "$VENV/bin/guidance-launch" demo
fi
