#!/usr/bin/env bash
# Run the whole test suite (sets up first when needed; quick when already set up).
#   ./test.sh [pytest args...]
set -euo pipefail
cd "$(dirname "$0")"
./setup.sh --no-demo --quiet
exec .venv/bin/python -m pytest "$@"
