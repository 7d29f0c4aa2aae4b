#!/usr/bin/env bash
# `cmake --install BUILD --prefix P` gives a trussplan that runs from P alone: it plans the
# installed data and its `serve` finds the installed viewer page without --web-dir.
set -euo pipefail
build=$1
prefix=$(mktemp -d)
trap 'kill "${server:-0}" 2>/dev/null || true; rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
exe=$prefix/bin/trussplan
"$exe" --version | grep -q "rule kernel"
"$exe" plan -q "$prefix/share/trussplan/data/nasa-102.json" | grep -q "objective (rotation): 240"
[ -f "$prefix/share/trussplan/web/index.html" ] || { echo "no installed page" >&2; exit 1; }
# The Python package, where the build made one: importable from the prefix alone.
module=$(find "$prefix" -name "_native*.so" -path "*/trussplan/*" | head -n 1)
if [ -n "$module" ]; then
  site=$(dirname "$(dirname "$module")")
  python=$(cat "$build/python/interpreter")
  (cd "$prefix" && PYTHONPATH=$site "$python" -c \
    "import trussplan; s = trussplan.Structure.from_file('share/trussplan/data/nasa-102.json'); assert trussplan.plan(s).objective == 240") ||
    { echo "the installed Python package does not plan" >&2; exit 1; }
fi
log=$prefix/serve.log
"$exe" serve "$prefix/share/trussplan/data/hexagon-1.json" --port 0 >"$log" 2>&1 &
server=$!
for _ in $(seq 50); do
  url=$(grep -oE "http://127.0.0.1:[0-9]+/" "$log" || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { cat "$log" >&2; exit 1; }
curl -sf "$url" | grep -qi "<html" || { echo "the installed server serves no page at $url" >&2; exit 1; }
echo "installed trussplan plans and serves its page${module:+; its Python package plans}"
