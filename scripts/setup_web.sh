#!/usr/bin/env bash
# Sets up the web side of Adam (docs/viewer.md): Node.js and npm to install the pinned
# front-end packages of web/ (three.js, which the build embeds into every replay page, and
# playwright-core for the browser tests), and Debian's Chromium for those tests.
#
#   scripts/setup_web.sh           install what is missing (run before configuring CMake)
#   scripts/setup_web.sh --check   exit 1, saying what is missing, without installing
#
# Idempotent and quiet when everything is there: Debian packages are installed only when
# missing (apt-get, as root or with sudo), and `npm ci` runs only when web/node_modules is
# missing or older than web/package-lock.json.
set -euo pipefail

WEB="$(cd "$(dirname "$0")/../web" && pwd)"
PACKAGES=(nodejs npm chromium)

missing=()
for p in "${PACKAGES[@]}"; do
  # A Node.js from another source (nodesource's nodejs bundles npm) counts as present.
  if [ "$p" = npm ] && command -v npm >/dev/null; then continue; fi
  if [ "$p" = nodejs ] && command -v node >/dev/null; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

stamp="$WEB/node_modules/.package-lock.json"   # written by npm ci / npm install
stale=0
if [ ! -f "$stamp" ] || [ "$WEB/package-lock.json" -nt "$stamp" ] || [ "$WEB/package.json" -nt "$stamp" ]; then
  stale=1
fi

if [ "${1:-}" = "--check" ]; then
  ok=0
  [ ${#missing[@]} -gt 0 ] && { echo "setup_web: missing Debian packages: ${missing[*]}" >&2; ok=1; }
  [ $stale -eq 1 ] && { echo "setup_web: web/node_modules is missing or older than web/package-lock.json" >&2; ok=1; }
  exit $ok
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "setup_web: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup_web: need root (or sudo) to install: ${missing[*]}" >&2; exit 2; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ $stale -eq 1 ]; then
  echo "setup_web: npm ci in web/"
  # playwright-core never downloads a browser; the tests use /usr/bin/chromium.
  (cd "$WEB" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  touch "$stamp"
fi
