#!/usr/bin/env bash
# `make bench`: every benchmark in bench/, in a bench-only venv (.venv-bench) that adds OMPL's Python
# wheel for the planner comparison. OMPL never enters the package's own venv or its tests.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BENCH_VENV="$ROOT/.venv-bench"
set +u; source "$ROOT/env.sh"; set -u
if [ ! -x "$BENCH_VENV/bin/python3" ] || ! "$BENCH_VENV/bin/python3" -c "import ompl, pybullet, shapely, trimesh, collada" 2>/dev/null; then
  echo "[bench] creating $BENCH_VENV (system site packages + ompl + tools/requirements.txt)"
  [ -x "$BENCH_VENV/bin/python3" ] || /usr/bin/python3 -m venv --system-site-packages "$BENCH_VENV"
  "$BENCH_VENV/bin/python3" -m pip install -q --disable-pip-version-check --no-deps ompl==2.0.1 \
    -r "$ROOT/tools/requirements.txt"
fi
status=0
for b in "$ROOT"/bench/*.py; do
  [ -n "${BENCH:-}" ] && [[ "$(basename "$b")" != *"$BENCH"* ]] && continue
  echo "== $(basename "$b")"
  "$BENCH_VENV/bin/python3" "$b" || status=1
done
exit $status
