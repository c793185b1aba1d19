#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs, once. Idempotent: does nothing
# when everything is present. Not root: prints the exact command and exits 1.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mapfile -t pkgs < <(grep -v '^\s*#' "$here/debian-packages.txt" | awk 'NF{print $1}')
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# Node.js runs the peer validators in the tests (gltf-validator, ajv-cli); the
# machine image may ship its own node, in which case Debian's is not needed.
command -v node >/dev/null 2>&1 || missing+=(nodejs npm)
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "deps: missing Debian packages: ${missing[*]}"
cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "deps: not root. Run this, then try again:"
  echo "  sudo sh -c '$cmd'"
  exit 1
fi
sh -c "$cmd"
