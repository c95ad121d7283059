#!/usr/bin/env bash
# The end-to-end test of `hpopt serve` in a real browser: Debian's Chromium
# headless, driven by playwright-core from npm (no browser download).
# Needs the release binary (`cargo test --release` builds it) and
# /usr/bin/chromium (`apt-get install -y chromium`; CHROMIUM overrides).
# Prints the measured latency, pointer event to redrawn curves.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
export HPOPT_CLI="${HPOPT_CLI:-$root/target/release/hpopt}"
if [ ! -x "$HPOPT_CLI" ]; then
    echo "tests/browser/test.sh: $HPOPT_CLI is missing; run \`cargo test --release\` (or cargo build --release) first" >&2
    exit 2
fi
if [ ! -x "${CHROMIUM:-/usr/bin/chromium}" ]; then
    echo "tests/browser/test.sh: no Chromium at ${CHROMIUM:-/usr/bin/chromium}; apt-get install -y chromium (or set CHROMIUM)" >&2
    exit 2
fi
cd "$here"
npm ci --no-audit --no-fund --loglevel=error
node --test serve.test.mjs
