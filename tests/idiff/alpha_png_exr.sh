#!/usr/bin/env bash
# One rendered frame with partial alpha, written as PNG (8-bit, straight alpha), as EXR (float,
# premultiplied) and as TIFF (float, straight, tagged unassociated), must compare equal within 8-bit quantisation with ffconform diff and with idiff: both read
# the PNG premultiplied and the EXR as stored (docs/diff.md, "Alpha").
# Bound, per channel: 2/255 = 0.00784 (the PNG's 8-bit colour and alpha are each within 1/2 LSB of the
# floats, scaled by the other factor <= 1, and OpenImageIO premultiplies 8-bit data in 8 bits, truncating:
# < 1 LSB); -fail 0.0079. A straight EXR would differ by up to (1 - a) * c, 0.3 on this frame.
# usage: alpha_png_exr.sh FFCONFORM SCENE WORKDIR; exit 0 equal, 1 not, 2 usage or a step failed,
# 77 idiff/oiiotool missing (CTest SKIP).
set -u
if [ $# -ne 3 ]; then
  echo "usage: alpha_png_exr.sh FFCONFORM SCENE WORKDIR" >&2
  exit 2
fi
ff=$1 scene=$2 dir=$3
for tool in idiff oiiotool; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIPPED: $tool is not on PATH; this test reads ffconform's files with OpenImageIO's tools (Debian: apt-get install openimageio-tools)"
    exit 77
  fi
done
mkdir -p "$dir" || exit 2
png=$dir/frame.png exr=$dir/frame.exr tif=$dir/frame.tif
for out in "$png" "$exr" "$tif"; do
  "$ff" render "$scene" --backend shim -o "$out" || { echo "alpha_png_exr.sh: ffconform render -o $out failed" >&2; exit 2; }
done
# The frame must hold partial alpha, or this checks nothing.
alpha=$(oiiotool --stats "$exr" | awk '/Stats Min:/ {min = $6} /Stats Max:/ {max = $6} END {print min, max}')
read -r amin amax <<<"$alpha"
if ! awk -v lo="$amin" -v hi="$amax" 'BEGIN {exit !(lo > 0 && lo < 1 && hi < 1)}'; then
  echo "alpha_png_exr.sh: $exr: alpha spans [$amin, $amax]; expected partial alpha (0 < a < 1) everywhere"
  exit 1
fi
status=0
for float_file in "$exr" "$tif"; do
  for tool in "$ff diff" idiff; do
    if ! text=$($tool -fail 0.0079 -warn 0.0079 "$png" "$float_file" 2>&1); then
      echo "alpha_png_exr.sh: $tool: the PNG and $float_file of one frame differ by more than 8-bit quantisation (0.0079):"
      printf '%s\n' "$text" | sed 's/^/    | /'
      status=1
    fi
  done
done
[ "$status" -eq 0 ] && echo "alpha_png_exr.sh: PNG, EXR and TIFF of one frame (alpha in [$amin, $amax]) equal within 0.0079 for ffconform diff and idiff"
exit "$status"
