#!/usr/bin/env bash
# The .deb: cpack -G DEB from this build (into a temp folder, not the build tree) holds the install layout
# under /usr, the project's version and its dependencies, and the binary it unpacks runs from wherever it is
# unpacked. Usage: package_test.sh BUILD_DIR VERSION
set -euo pipefail
build=$(cd "$1" && pwd -P)
version=$2
fail() { echo "package_test: $*" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/ffconform-package-XXXXXX")
trap 'rm -rf "$work"' EXIT
unset FFCONFORM_SUITES FFCONFORM_SHIM_LIBRARY

cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out" >"$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log" >&2; fail "cpack -G DEB failed"; }
debs=("$work"/out/*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || fail "cpack made ${#debs[@]} .deb files; expected one"
deb=${debs[0]}
[ "$(basename "$deb")" = "ffconform_${version}_$(dpkg --print-architecture).deb" ] || fail "package file name $(basename "$deb")"

dpkg-deb -c "$deb" | awk '{print $6}' >"$work/files"
for f in ./usr/bin/ffconform ./usr/lib/ffconform/libOSMesa.so.8 ./usr/lib/ffconform/ffconform-worker ./usr/share/ffconform/suites/default/directional.json \
  ./usr/share/ffconform/suites/extremes/ ./usr/lib/cmake/ffconform/ffconformConfig.cmake \
  ./usr/lib/cmake/ffconform/ffconformConfigVersion.cmake ./usr/lib/cmake/ffconform/FFConformSuite.cmake \
  ./usr/share/doc/ffconform/README.md; do
  grep -qxF -- "$f" "$work/files" || fail "the package has no $f"
done
stray=$(grep libOSMesa "$work/files" | grep -v '^\./usr/lib/ffconform/' || true)
[ -z "$stray" ] || fail "the package puts $stray outside /usr/lib/ffconform/, where it shadows Mesa's libOSMesa.so.8"

dpkg-deb -I "$deb" >"$work/control"
field() { sed -n "s/^ $1: //p" "$work/control"; }
[ "$(field Package)" = ffconform ] || fail "Package: $(field Package); expected ffconform"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version); expected $version"
depends=$(field Depends)
packages=" $(sed 's/([^)]*)//g; s/,/ /g' <<<"$depends" | tr -s ' ') "
for dep in libosmesa6 libopenimageio2.4 libstdc++6 libc6; do
  [[ "$packages" == *" $dep "* ]] || fail "Depends: $depends; expected it to name $dep"
done

# Unpacked anywhere (not under /usr), it finds its shim and suites relative to itself.
dpkg-deb -x "$deb" "$work/root"
got=$("$work/root/usr/bin/ffconform" --version)
[ "$got" = "ffconform $version" ] || fail "the packaged --version printed \"$got\""
"$work/root/usr/bin/ffconform" list default >/dev/null || fail "the packaged binary cannot list the suite default"
echo "package_test: $(basename "$deb"): $(wc -l <"$work/files") entries; Depends: $depends"
