#!/bin/bash
# Rebuilds npm-cache.tar.xz (the offline cache install_decoder.sh installs from) from npm's
# registry, for the versions in package.json; also rewrites package-lock.json. Needs network.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$here/package.json" "$tmp/"
(cd "$tmp" && npm install --package-lock-only --cache "$tmp/cache" --no-audit --no-fund --loglevel=error &&
  npm ci --cache "$tmp/cache" --no-audit --no-fund --loglevel=error)
rm -rf "$tmp/cache/_logs"
cp "$tmp/package-lock.json" "$here/package-lock.json"
tar -cJf "$here/npm-cache.tar.xz" -C "$tmp" cache
ls -l "$here/npm-cache.tar.xz"
