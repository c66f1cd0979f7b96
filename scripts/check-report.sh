#!/usr/bin/env bash
# Renders a report's index.html in headless Chromium to a PNG and checks that
# the picture is not trivial (not blank, not tiny), so that a person can look
# at what a sports scientist would see. Not part of `cargo test`: it needs
# Chromium, which CI need not install.
#
# Usage:
#   scripts/check-report.sh [REPORT_DIR] [OUT.png]
#
# Without REPORT_DIR it runs `takeoff demo --out target/check-report/demo`
# first and checks that report. The screenshot goes to OUT.png (default
# REPORT_DIR/screenshot.png); every SVG of the report is also rendered alone
# to REPORT_DIR/png/NAME.png when rsvg-convert is installed.
#
# Installs Debian's chromium (apt-get) when it is missing; needs root for that.
set -euo pipefail
cd "$(dirname "$0")/.."

report="${1:-}"
if [[ -z "$report" ]]; then
    report=target/check-report/demo
    mkdir -p "$(dirname "$report")"
    cargo build --release --quiet
    ./target/release/takeoff --quiet demo --out "$report" --force >/dev/null
fi
index="$report/index.html"
[[ -f "$index" ]] || { echo "error: $index does not exist" >&2; exit 2; }
out="${2:-$report/screenshot.png}"

if ! command -v chromium >/dev/null 2>&1; then
    echo "installing chromium (apt-get) ..." >&2
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi

profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
abs_index="$(cd "$(dirname "$index")" && pwd)/$(basename "$index")"
abs_out="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
rm -f "$abs_out"
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --hide-scrollbars \
    --user-data-dir="$profile" --screenshot="$abs_out" --window-size=1400,3000 \
    "file://$abs_index" >/dev/null 2>&1 || true
[[ -s "$abs_out" ]] || { echo "error: chromium wrote no screenshot" >&2; exit 1; }

# Non-trivial: a PNG of the requested size, large enough in bytes to hold
# text and curves (a blank page compresses to a few kB), and not one colour.
python3 - "$abs_out" <<'EOF'
import struct, sys, zlib
path = sys.argv[1]
data = open(path, 'rb').read()
if data[:8] != b'\x89PNG\r\n\x1a\n':
    sys.exit(f"error: {path} is not a PNG")
w, h = struct.unpack('>II', data[16:24])
if w < 1000 or h < 1000:
    sys.exit(f"error: screenshot is only {w}x{h}")
if len(data) < 100_000:
    sys.exit(f"error: screenshot is only {len(data)} bytes: a blank or nearly blank page")
# Decode the IDAT stream and count distinct byte values of the scanlines.
pos, idat = 8, b''
while pos < len(data):
    n, kind = struct.unpack('>I4s', data[pos:pos + 8])
    if kind == b'IDAT':
        idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
raw = zlib.decompress(idat)
distinct = len(set(raw[:2_000_000]))
if distinct < 50:
    sys.exit(f"error: screenshot has only {distinct} distinct byte values: nearly one colour")
print(f"ok: {path}: {w}x{h}, {len(data)} bytes")
EOF

if command -v rsvg-convert >/dev/null 2>&1; then
    mkdir -p "$report/png"
    for svg in "$report"/*.svg; do
        rsvg-convert "$svg" -o "$report/png/$(basename "${svg%.svg}").png"
    done
    echo "ok: every SVG rendered to $report/png/"
fi
