#!/usr/bin/env bash
# Installs the browser test's npm packages exactly as pinned in web-tests/package-lock.json
# (playwright-core only: it drives Debian's chromium, and no browser is downloaded).
# Needs node and npm: scripts/setup.sh installs nodejs and chromium; npm comes with nodejs from
# some sources and is Debian's npm package otherwise (installed here when missing, as root).
#
# Where something is missing or cannot be installed (no node, no chromium, no network) it says
# so and exits 0: the browser test then reports itself skipped, and the rest of the suite
# (scripts/test.sh) still runs. --require makes any of these an error (exit 1).
set -uo pipefail
cd "$(dirname "$0")/../web-tests" || exit 1
require=0
[ "${1:-}" = "--require" ] && require=1

give_up() {
  echo "camruler web-test-setup: $1; the browser test will report itself skipped" >&2
  exit "$require"
}

command -v node >/dev/null 2>&1 || give_up "node not found (scripts/setup.sh installs it)"
command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 ||
  give_up "chromium not found (scripts/setup.sh installs it)"
if [ -f node_modules/playwright-core/package.json ] &&
   [ "$(node -p "require('./node_modules/playwright-core/package.json').version")" = \
     "$(node -p "require('./package-lock.json').packages['node_modules/playwright-core'].version")" ]; then
  exit 0  # already installed at the pinned version
fi
if ! command -v npm >/dev/null 2>&1; then
  if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "camruler web-test-setup: installing npm" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm >/dev/null ||
      give_up "npm could not be installed"
  else
    give_up "npm not found; install it (as root: apt-get install npm)"
  fi
fi
PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --ignore-scripts --loglevel=error ||
  give_up "npm ci of the pinned playwright-core failed (no network?)"
