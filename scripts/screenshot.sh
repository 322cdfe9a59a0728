#!/usr/bin/env bash
# Screenshots of a bks report in a real browser (issue 15, item 7): headless Chromium renders
# DIR/index.html (full page) and one figure, so the report is checked as a reader sees it.
#
#   scripts/screenshot.sh REPORT_DIR [FIGURE.svg] [OUT_DIR]
#
# REPORT_DIR  a `bks validate` output directory (holds index.html)
# FIGURE.svg  a figure file inside REPORT_DIR (default: the first fig*.svg)
# OUT_DIR     where the PNGs go (default: REPORT_DIR/screenshots)
#
# Chromium: `chromium` on PATH, else apt-get install chromium (Debian; needs root or sudo), else
# a pip-installed Playwright Chromium (python3 -m pip install --user playwright &&
# python3 -m playwright install chromium). Writes OUT_DIR/index.png and OUT_DIR/<figure>.png,
# each first to a temporary name and then renamed, and prints their paths.
set -euo pipefail

die() { echo "screenshot.sh: $*" >&2; exit 2; }

[ $# -ge 1 ] && [ $# -le 3 ] || die "usage: scripts/screenshot.sh REPORT_DIR [FIGURE.svg] [OUT_DIR]"
dir=$(cd "$1" 2>/dev/null && pwd) || die "REPORT_DIR $1: not a directory"
[ -f "$dir/index.html" ] || die "REPORT_DIR $dir: no index.html (not a bks validate report)"
fig=${2:-}
if [ -z "$fig" ]; then
  fig=$(cd "$dir" && ls fig*.svg 2>/dev/null | head -1 || true)
  [ -n "$fig" ] || die "REPORT_DIR $dir: no fig*.svg; pass FIGURE.svg"
fi
[ -f "$dir/$fig" ] || die "FIGURE.svg $fig: not a file in $dir"
out=${3:-$dir/screenshots}
mkdir -p "$out" || die "OUT_DIR $out: cannot create"

find_chromium() {
  for c in chromium chromium-browser google-chrome; do
    if command -v "$c" >/dev/null 2>&1; then command -v "$c"; return 0; fi
  done
  local pw
  pw=$(ls -d "$HOME"/.cache/ms-playwright/chromium-*/chrome-linux/chrome 2>/dev/null | head -1 || true)
  [ -n "$pw" ] && { echo "$pw"; return 0; }
  return 1
}

chrome=$(find_chromium || true)
if [ -z "$chrome" ]; then
  echo "screenshot.sh: chromium not found; installing it with apt-get" >&2
  sudo_=""
  [ "$(id -u)" -eq 0 ] || sudo_="sudo"
  if $sudo_ apt-get update -qq && $sudo_ apt-get install -y -qq --no-install-recommends chromium fonts-dejavu-core >/dev/null; then
    chrome=$(find_chromium || true)
  fi
fi
if [ -z "$chrome" ]; then
  echo "screenshot.sh: apt-get failed; trying Playwright's Chromium via pip" >&2
  python3 -m pip install --user -q playwright && python3 -m playwright install chromium >/dev/null
  chrome=$(find_chromium || true)
fi
[ -n "$chrome" ] || die "no Chromium: install chromium (apt) or playwright (pip) and retry"

# Page height: a long report needs a tall window for a full-page screenshot.
shot() { # url out.png width height
  local tmp="$2.tmp.png"
  "$chrome" --headless --no-sandbox --disable-gpu --hide-scrollbars \
    --window-size="$3,$4" --screenshot="$tmp" "$1" >/dev/null 2>&1 \
    || die "chromium failed on $1"
  [ -s "$tmp" ] || die "chromium wrote no screenshot for $1"
  mv -f "$tmp" "$2"
  echo "$2"
}
height=${SCREENSHOT_HEIGHT:-2400}
shot "file://$dir/index.html" "$out/index.png" 1360 "$height"
shot "file://$dir/$fig" "$out/${fig%.svg}.png" 1300 900
