#!/bin/sh
# Runs every example on Mesa and on the shim's drop-in, llvmpipe against FFSHIM_PROFILE=llvmpipe and softpipe
# against FFSHIM_PROFILE=softpipe, and compares the frames byte for byte: the GLUT programs' dumped frames
# (FFCONFORM_GLUT_DUMP_DIR) and osmesa_quadrics' image. Prints one line per example and driver, and exits 1 if any
# frame differs. A check by hand; `ffconform exec` is what CI runs.
#   examples/compare_backends.sh [build folder, default ./build]
set -u
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
mesa=$(pkg-config --variable=libdir osmesa)/libOSMesa.so.8
shim=$build/lib/ffconform/libOSMesa.so.8
glut=$build/lib/ffconform/glut
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
run() { # NAME SIDE DRIVER LIBRARY: the frames in $work/NAME/SIDE-DRIVER
    out=$work/$1/$2-$3
    mkdir -p "$out"
    events=
    [ -f "$here/$1.events" ] && events=$here/$1.events
    if [ "$1" = osmesa_quadrics ]; then
        LD_PRELOAD=$4 GALLIUM_DRIVER=$3 FFSHIM_PROFILE=$3 "$build/examples/$1" "$out/frame-0001.ppm"
    else
        LD_PRELOAD=$4 LD_LIBRARY_PATH="$glut${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" GALLIUM_DRIVER=$3 \
            FFSHIM_PROFILE=$3 FFCONFORM_GLUT_FRAMES=3 FFCONFORM_GLUT_DUMP_DIR=$out FFCONFORM_GLUT_EVENTS=$events \
            "$build/examples/$1"
    fi
}
for name in material_grid moving_light spotlights color_material teapot wire_overlay fog keyboard osmesa_quadrics; do
    for driver in llvmpipe softpipe; do
        run $name mesa $driver "$mesa" && run $name shim $driver "$shim" || { echo "$name $driver: FAILED to run"; status=1; continue; }
        differ=
        for f in "$work/$name/mesa-$driver"/*.ppm; do
            cmp -s "$f" "$work/$name/shim-$driver/$(basename "$f")" || differ="$differ $(basename "$f")"
        done
        n=$(ls "$work/$name/mesa-$driver" | wc -l)
        if [ -z "$differ" ]; then
            echo "$name $driver: $n frame(s) identical"
        else
            echo "$name $driver: frames differ:$differ"
            status=1
        fi
    done
done
exit $status
