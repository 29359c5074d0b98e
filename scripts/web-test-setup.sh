#!/usr/bin/env bash
# Installs the browser test's npm packages exactly as pinned in web-tests/package-lock.json
# (playwright-core only: it drives Debian's chromium, and no browser is downloaded).
# Needs node and npm: scripts/setup.sh installs nodejs and chromium; npm comes with nodejs from
# some sources and is Debian's npm package otherwise (installed here when missing, as root).
set -euo pipefail
cd "$(dirname "$0")/../web-tests"
if ! command -v npm >/dev/null 2>&1; then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "camruler web-test-setup: installing npm" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm >/dev/null
  else
    echo "camruler web-test-setup: npm not found; install nodejs and npm (as root: apt-get install nodejs npm)" >&2
    exit 1
  fi
fi
if [ -f node_modules/playwright-core/package.json ] &&
   [ "$(node -p "require('./node_modules/playwright-core/package.json').version")" = \
     "$(node -p "require('./package-lock.json').packages['node_modules/playwright-core'].version")" ]; then
  exit 0  # already installed at the pinned version
fi
PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --ignore-scripts --loglevel=error
