#!/usr/bin/env bash
# Installs the npm peer tools the tests use (gltf-validator, ajv-cli; ws, playwright-core,
# iwer for the phone bridge tests) into
# tools/node/node_modules from the committed lock file. Tests that need them
# skip when node is absent.
set -euo pipefail
cd "$(dirname "$0")/../tools/node"
command -v npm >/dev/null 2>&1 || { echo "node-deps: npm not found; node-based tests will skip"; exit 0; }
if [ -d node_modules ] && [ node_modules/.package-lock.json -nt package-lock.json ]; then exit 0; fi
npm ci --no-audit --no-fund --loglevel=error
