#!/usr/bin/env bash
# Installs the viewer's npm packages (three.js for the page, playwright-core for the browser test)
# into viewer/node_modules, exactly as package-lock.json pins them, when they are missing or older
# than the lock file. Needs node and npm (Debian: nodejs, npm) and the npm registry.
# Usage: viewer/setup.sh
set -euo pipefail
cd "$(dirname "$0")"
stamp=node_modules/.package-lock.json
if [ -f "$stamp" ] && [ "$stamp" -nt package-lock.json ] && [ -f node_modules/three/package.json ]; then
  echo "viewer: npm packages present"
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "viewer: npm not found; install nodejs and npm (scripts/setup.sh), then run viewer/setup.sh" >&2
  exit 1
fi
echo "viewer: npm ci (three.js, playwright-core)"
npm ci --no-audit --no-fund
