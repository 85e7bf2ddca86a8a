#!/bin/bash
# Installs the pinned NMEA 2000 decoder (@canboat/canboatjs, package-lock.json) into
# tests/hil/node_modules with `npm ci`, offline, from the vendored npm cache npm-cache.tar.xz:
# CI reaches Debian's registry only, not npm's. npm checks every package against the lock file's
# integrity hashes. To change the version: edit package.json, then refresh_npm_cache.sh (online).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
command -v npm >/dev/null || { echo "install_decoder.sh: npm is not installed (Debian packages nodejs, npm)" >&2; exit 1; }
# Up to date when installed from this very lock file (the stamp written below).
stamp="$here/node_modules/.installed-from-lock"
if [ -x "$here/node_modules/.bin/analyzerjs" ] && cmp -s "$here/package-lock.json" "$stamp"; then
  exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tar -xJf "$here/npm-cache.tar.xz" -C "$tmp"
(cd "$here" && npm ci --offline --cache "$tmp/cache" --no-audit --no-fund --loglevel=error)
cp "$here/package-lock.json" "$stamp"
echo "install_decoder.sh: canboatjs $(node -p "require('$here/node_modules/@canboat/canboatjs/package.json').version") installed"
