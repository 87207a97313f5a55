#!/usr/bin/env bash
# Installs the viewer's npm packages (three.js for the page, playwright-core for the browser test)
# into viewer/node_modules, exactly as package-lock.json pins them, when they are missing or older
# than the lock file. Needs node and npm (Debian: nodejs, npm) and the npm registry.
# Usage: viewer/setup.sh [--main]    (--main: three.js only, what `armkin serve` needs)
set -euo pipefail
cd "$(dirname "$0")"
main_only=0
[ "${1:-}" = --main ] && main_only=1
stamp=node_modules/.package-lock.json
if [ -f "$stamp" ] && [ "$stamp" -nt package-lock.json ] && [ -f node_modules/three/package.json ] &&
   { [ "$main_only" = 1 ] || [ -f node_modules/playwright-core/package.json ]; }; then
  echo "viewer: npm packages present"
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "viewer: npm not found; install nodejs and npm (scripts/setup.sh), then run viewer/setup.sh" >&2
  exit 1
fi
if [ "$main_only" = 1 ]; then
  echo "viewer: npm ci --omit=dev (three.js)"
  npm ci --no-audit --no-fund --omit=dev
else
  echo "viewer: npm ci (three.js, playwright-core)"
  npm ci --no-audit --no-fund
fi
