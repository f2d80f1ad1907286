#!/usr/bin/env bash
# Python packages Debian does not ship, installed for Debian's python (the one ROS uses).
set -euo pipefail
want=$(grep -v '^#' "$(dirname "$0")/pip.txt" 2>/dev/null || true)
[ -n "$want" ] || exit 0
for spec in $want; do
  name=${spec%%[=<>]*}
  /usr/bin/python3 -c "import importlib.metadata as m; m.version('$name')" 2>/dev/null && continue
  /usr/bin/python3 -m pip install -q --break-system-packages "$spec"
done
