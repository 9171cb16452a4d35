#!/usr/bin/env bash
# SUMO for a machine without it (the GPU machine): packs, from this machine's installed SUMO 1.15 (Debian 12),
# the server `sumo` with the shared libraries it loads, libtraci's client library and SUMO's C++ headers, the
# XML schemas, and the corridors' built networks (netconvert pulls in GDAL and ~60 more libraries: the built
# .net.xml files are carried instead) into one xz tarball, default .deps/sumo-bundle.tar.xz (ignored).
#
#   bash tools/sumo_bundle.sh [BUILD_DIR]    # BUILD_DIR: a configured build with SUMO (default build/cpu-release)
#
# Unpacked (tar -xJf ... -C DIR), DIR/sumo-bundle/ holds
#   bin/sumo           the server, a wrapper that sets LD_LIBRARY_PATH and SUMO_HOME to the bundle
#   libexec/sumo       Debian's binary
#   lib/               the libraries sumo loads, except the C/C++ runtime (libc, libm, libstdc++, libgcc_s,
#                      ...), which a newer distribution has in a backward-compatible version; plus libtracicpp.so
#   include/libsumo/   SUMO's headers (libtraci.h, the TraCI data types)
#   share/sumo/data/xsd/  the XML schemas SUMO validates its inputs against
#   networks/NAME/     NAME.net.xml per corridor (and the cosim test network), with NAME.sources.sha256: the
#                      hashes of the plain XML it was built from, checked when CMake uses it
#   MANIFEST.txt       the Debian packages and versions the files come from
# and CMake builds the client-only configuration from it: -DECO_SUMO_CLIENT_ONLY=ON -DECO_SUMO_ROOT=DIR/sumo-bundle.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/cpu-release}
out=${ECO_SUMO_BUNDLE:-.deps/sumo-bundle.tar.xz}
sumo_bin=$(command -v sumo) || { echo "sumo_bundle: no sumo on PATH (apt-get install sumo)" >&2; exit 2; }
traci_lib=/usr/lib/x86_64-linux-gnu/libtracicpp.so
[[ -f $traci_lib && -f /usr/include/libsumo/libtraci.h ]] \
  || { echo "sumo_bundle: $traci_lib or /usr/include/libsumo/libtraci.h missing (package sumo)" >&2; exit 2; }
[[ -f $build/CMakeCache.txt ]] || { echo "sumo_bundle: $build is not a configured build folder" >&2; exit 2; }

# The networks, as this tree's build makes them.
cmake --build "$build" --target corridors eco_cosim_test_net > /dev/null \
  || { echo "sumo_bundle: building the networks in $build failed (configured with SUMO?)" >&2; exit 1; }

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
root=$stage/sumo-bundle
mkdir -p "$root"/{bin,libexec,lib,include,share/sumo/data,networks}

cp "$sumo_bin" "$root/libexec/sumo"
cp "$traci_lib" "$root/lib/"
cp -r /usr/include/libsumo "$root/include/"
cp -r /usr/share/sumo/data/xsd "$root/share/sumo/data/"

# The C and C++ runtime stay the target's own: glibc and libstdc++ keep old symbol versions working
# (sumo needs GLIBC_2.34 and GLIBCXX_3.4.29 at most), and a second copy of them in one process would break.
runtime='/(ld-linux-x86-64|libc|libm|libmvec|libresolv|libpthread|libdl|librt|libstdc\+\+|libgcc_s)\.so'
mapfile -t libs < <(ldd "$sumo_bin" | awk '$3 ~ /^\//{print $3}' | grep -vE "$runtime")
for lib in "${libs[@]}"; do cp -L "$lib" "$root/lib/$(basename "$lib")"; done
if ldd "$sumo_bin" | grep -q 'not found'; then
  echo "sumo_bundle: sumo has unresolved libraries here:" >&2
  ldd "$sumo_bin" | grep 'not found' >&2
  exit 1
fi

cat > "$root/bin/sumo" << 'EOF'
#!/bin/sh
# SUMO's server with the bundle's libraries and schemas.
here=$(cd "$(dirname "$0")/.." && pwd)
LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" SUMO_HOME="${SUMO_HOME:-$here/share/sumo}" \
  exec "$here/libexec/sumo" "$@"
EOF
chmod +x "$root/bin/sumo"

# Each network with the hashes of its sources (the files the build's netconvert rule reads).
add_network() {  # NAME BUILT_NET SOURCE_DIR SOURCE_FILES...
  local name=$1 net=$2 src=$3
  shift 3
  mkdir -p "$root/networks/$name"
  cp "$net" "$root/networks/$name/$name.net.xml"
  (cd "$src" && sha256sum "$@") > "$root/networks/$name/$name.sources.sha256"
}
for c in urban mixed actuated smoke; do
  add_network "$c" "$build/sumo_networks/$c/$c.net.xml" "sumo_networks/$c" \
    "$c.netccfg" "$c.nod.xml" "$c.edg.xml" "$c.tll.xml"
done
add_network straight "$build/tests/data/cosim_straight/straight.net.xml" tests/data/cosim_straight \
  straight.nod.xml straight.edg.xml straight.con.xml straight.tll.xml

{
  echo "SUMO bundle, made $(date -u +%Y-%m-%dT%H:%MZ) on $(. /etc/os-release && echo "$PRETTY_NAME")"
  "$sumo_bin" --version 2>/dev/null | sed -n 1p  # sed reads to the end: no SIGPIPE under pipefail
  echo "packages:"
  for f in "$sumo_bin" "$traci_lib" "${libs[@]}"; do
    real=$(readlink -f "$f")  # dpkg knows the file under /usr/lib or /lib (merged /usr)
    dpkg -S "$real" 2> /dev/null || dpkg -S "${real#/usr}" 2> /dev/null || echo "unknown: $f"
  done | cut -d: -f1 | sort -u | while read -r pkg; do
    echo "  $pkg $(dpkg-query -W -f='${Version}' "$pkg" 2> /dev/null)"
  done
} > "$root/MANIFEST.txt"

mkdir -p "$(dirname "$out")"
tar -C "$stage" -cf - sumo-bundle | xz -T2 -9 > "$out.partial"
mv "$out.partial" "$out"
echo "sumo_bundle: $out ($(du -h "$out" | cut -f1); $(du -sh "$root" | cut -f1) unpacked, $(ls "$root/lib" | wc -l) libraries)"
