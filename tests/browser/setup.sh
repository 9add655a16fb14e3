#!/usr/bin/env bash
# Installs the browser test's pinned npm packages (playwright-core only) from package-lock.json.
# The browser itself is Debian's chromium (/usr/bin/chromium); nothing is downloaded for it.
set -euo pipefail
cd "$(dirname "$0")"
if [ ! -d node_modules/playwright-core ]; then
  npm ci --no-audit --no-fund
fi
