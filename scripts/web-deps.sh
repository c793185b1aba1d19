#!/usr/bin/env bash
# Fetches what the WebAssembly build needs and emscripten lacks into DIR (default
# build-web/deps): libyaml 0.2.5 and Draco 1.5.5 (its decoder: src/draco only) from
# Debian's source packages, through apt-get source with
# a private apt configuration (a deb-src entry for bookworm main; the machine's own apt
# setup is not touched). apt checks the source against the signed Sources index.
# Idempotent: does nothing when DIR already holds the sources. Prints the libyaml
# directory, then the Draco one.
set -euo pipefail
dir=${1:-build-web/deps}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
src="$dir/libyaml-0.2.5"
draco="$dir/draco-1.5.5"
if [ -f "$src/src/api.c" ] && [ -f "$draco/src/draco/compression/decode.cc" ]; then echo "$src"; echo "$draco"; exit 0; fi
command -v emcc >/dev/null 2>&1 || { echo "web-deps: emcc not found (apt-get install emscripten; scripts/deps.sh)" >&2; exit 1; }
apt_dir="$dir/apt"
mkdir -p "$apt_dir/lists/partial" "$apt_dir/dl"
echo "deb-src [signed-by=/usr/share/keyrings/debian-archive-keyring.gpg] http://deb.debian.org/debian bookworm main" \
  > "$apt_dir/sources.list"
opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
      -o "Dir::State::Lists=$apt_dir/lists" -o "Debug::NoLocking=1" -o "APT::Sandbox::User=root")
[ -f "$apt_dir/lists/deb.debian.org_debian_dists_bookworm_InRelease" ] || apt-get "${opts[@]}" -qq update >&2
if [ ! -f "$src/src/api.c" ]; then
  (cd "$apt_dir/dl" && apt-get "${opts[@]}" -qq source --download-only libyaml=0.2.5-1 >&2)
  tar -xzf "$apt_dir/dl/libyaml_0.2.5.orig.tar.gz" -C "$dir"
  [ -f "$src/src/api.c" ] || { echo "web-deps: libyaml source not where expected ($src)" >&2; exit 1; }
fi
if [ ! -f "$draco/src/draco/compression/decode.cc" ]; then
  # 37 MB of orig tarball, of which the web build compiles the decoder's 50 files
  (cd "$apt_dir/dl" && apt-get "${opts[@]}" -qq source --download-only draco=1.5.5+dfsg-2 >&2)
  rm -rf "$dir/draco-unpack" && mkdir -p "$dir/draco-unpack"
  tar -xJf "$apt_dir/dl/draco_1.5.5+dfsg.orig.tar.xz" -C "$dir/draco-unpack" --wildcards '*/src/draco/*' '*/LICENSE'
  rm -rf "$draco" && mv "$dir"/draco-unpack/* "$draco" && rmdir "$dir/draco-unpack"
  [ -f "$draco/src/draco/compression/decode.cc" ] || { echo "web-deps: Draco source not where expected ($draco)" >&2; exit 1; }
fi
echo "$src"
echo "$draco"
