#!/usr/bin/env bash
# Renders the README's pictures: the SVGs of the case-study report
# (out/planetary-report/, from scripts/run-case-study.sh) and of the sweep
# (out/scalability/summary.svg, from scripts/run-scalability.sh) as PNG files
# under docs/img/, and a screenshot of the report's viewer (iteration 2 at
# t = 20, headless Chromium: scripts/viewer-screenshot.py). Run both scripts
# first.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh --docs
report=out/planetary-report
last=$(ls "${report}"/plan-*.svg | sed 's/.*plan-\([0-9]*\)\.svg/\1/' | sort -n | tail -1)
mkdir -p docs/img
render() { rsvg-convert -w 1100 "$1" -o "$2" && echo "render-docs: $2"; }
render "${report}/run.svg" docs/img/case-study-run.png
render "${report}/map-truth.svg" docs/img/case-study-map-truth.png
render "${report}/map-belief.svg" docs/img/case-study-map-belief.png
render "${report}/plan-${last}.svg" "docs/img/case-study-plan-${last}.png"
render out/scalability/summary.svg docs/img/scalability.png
/usr/bin/python3 scripts/viewer-screenshot.py "${report}/viewer.html" \
  docs/img/viewer.png --iteration 2 --time 20 --size 1400x800
