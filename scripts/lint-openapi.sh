#!/bin/sh
# Lints openapi.yaml with Redocly CLI, pinned, from the npm registry: installed on first use into
# a cache directory outside the work tree (no package.json, nothing saved), then reused.
# Settings and the reasons for them: scripts/redocly.yaml (the strict rule set: any finding fails).
# Usage: scripts/lint-openapi.sh   (needs node >= 20 and npm; exit non-zero on any finding)
set -eu
VERSION=2.77.0
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${HANDEYE_LINT_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/handeye/redocly-cli-$VERSION}
command -v npm >/dev/null || { echo "lint-openapi.sh: npm is not installed" >&2; exit 1; }
REDOCLY="$CACHE/node_modules/.bin/redocly"
if [ ! -x "$REDOCLY" ]; then
  mkdir -p "$CACHE"
  npm install --prefix "$CACHE" --no-save --no-audit --no-fund --loglevel=error \
    "@redocly/cli@$VERSION" >&2
fi
# No usage data sent from CI or a developer's machine.
REDOCLY_TELEMETRY=off "$REDOCLY" lint --config "$ROOT/scripts/redocly.yaml" "$ROOT/openapi.yaml"
