#!/usr/bin/env bash
# Renders DIR/report.html (written by `tandem report DIR`) in headless Chromium: a screenshot
# DIR/report.png (1400 x 4000 by default) and the DOM after the scripts ran, DIR/report.dom.html;
# then checks that every figure id is in the DOM and the playback script ran.
# Usage: tools/check_report.sh DIR [WIDTH,HEIGHT]     (Chromium: $TANDEM_CHROMIUM or chromium)
set -euo pipefail
dir=${1:?usage: tools/check_report.sh DIR [WIDTH,HEIGHT]}
size=${2:-1400,4000}
report="$(cd "$dir" && pwd)/report.html"
[[ -f "$report" ]] || { echo "check_report: $report: missing (run: tandem report $dir)" >&2; exit 2; }
chromium=${TANDEM_CHROMIUM:-$(command -v chromium || command -v chromium-browser || command -v google-chrome || true)}
[[ -n "$chromium" ]] || { echo "check_report: no Chromium (apt-get install -y chromium)" >&2; exit 2; }
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking
       --disable-component-update --disable-sync --disable-dev-shm-usage --hide-scrollbars --user-data-dir="$profile")
timeout 180 "$chromium" "${flags[@]}" --window-size="$size" --screenshot="$dir/report.png" "file://$report" >/dev/null 2>&1
timeout 180 "$chromium" "${flags[@]}" --virtual-time-budget=2000 --dump-dom "file://$report" >"$dir/report.dom.html" 2>/dev/null
status=0
for id in fig-motion fig-joints fig-torques fig-manipulability fig-clearance fig-playback summary-table; do
  grep -q "id=\"$id\"" "$dir/report.dom.html" || { echo "check_report: $id missing from the rendered DOM" >&2; status=1; }
done
grep -q 'data-playback-ready="' "$dir/report.dom.html" || { echo "check_report: the playback script did not run" >&2; status=1; }
bytes=$(stat -c %s "$dir/report.png")
(( bytes > 150000 )) || { echo "check_report: $dir/report.png is only $bytes bytes: blank page?" >&2; status=1; }
echo "screenshot: $dir/report.png ($bytes bytes); DOM: $dir/report.dom.html"
exit $status
