#!/usr/bin/env bash
# Fetches what the WebAssembly build needs and emscripten lacks into DIR (default
# build-web/deps): libyaml 0.2.5 from Debian's source package, through apt-get source with
# a private apt configuration (a deb-src entry for bookworm main; the machine's own apt
# setup is not touched). apt checks the source against the signed Sources index.
# Idempotent: does nothing when DIR already holds the source.
set -euo pipefail
dir=${1:-build-web/deps}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
src="$dir/libyaml-0.2.5"
if [ -f "$src/src/api.c" ]; then echo "$src"; exit 0; fi
command -v emcc >/dev/null 2>&1 || { echo "web-deps: emcc not found (apt-get install emscripten; scripts/deps.sh)" >&2; exit 1; }
apt_dir="$dir/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/dl"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian bookworm main" \
  > "$apt_dir/sources.list"
opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
      -o "Dir::State::Lists=$apt_dir/lists" -o "Debug::NoLocking=1" -o "APT::Sandbox::User=root")
apt-get "${opts[@]}" -qq update >&2
(cd "$apt_dir/dl" && apt-get "${opts[@]}" -qq source --download-only libyaml=0.2.5-1 >&2)
tar -xzf "$apt_dir/dl/libyaml_0.2.5.orig.tar.gz" -C "$dir"
[ -f "$src/src/api.c" ] || { echo "web-deps: libyaml source not where expected ($src)" >&2; exit 1; }
echo "$src"
