# Sourced by the GPU scripts (gpu_check.sh, gpu_cosim.sh): sets dep_args (CMake arguments) so that ecodrive builds
# on a machine that lacks some of its Debian libraries (the GPU machine: Ubuntu, no internet). The .deb files in
# .deps/debs/ are unpacked into /tmp/eco-deps and used where the system has no copy of its own:
#   Boost.Program_options (libboost1.74-dev, libboost-program-options1.74-dev and its shared library
#   libboost-program-options1.74.0, which a machine with Boost of its own links), Google Highway (libhwy-dev,
#   libhwy1), nlohmann-json (nlohmann-json3-dev), pugixml (libpugixml-dev, libpugixml1v5), OpenSSL (libssl-dev,
#   libssl3). Fetch them once on a Debian 12 machine:
#     mkdir -p .deps/debs && cd .deps/debs && apt-get download libboost1.74-dev libboost-program-options1.74-dev \
#       libboost-program-options1.74.0 libhwy-dev libhwy1 nlohmann-json3-dev libpugixml-dev libpugixml1v5 \
#       libssl-dev libssl3
# The unpacked shared libraries go on LD_LIBRARY_PATH for the binaries built against them.
dep_args=()
deps_root=/tmp/eco-deps
if ls .deps/debs/*.deb > /dev/null 2>&1; then
  rm -rf "$deps_root" && mkdir -p "$deps_root/boost/lib"
  for deb in .deps/debs/*.deb; do dpkg-deb -x "$deb" "$deps_root"; done
  dep_args+=(-DCMAKE_PREFIX_PATH="$deps_root/usr")
  export LD_LIBRARY_PATH="$deps_root/usr/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  [[ -f /usr/include/openssl/ssl.h ]] || dep_args+=(-DOPENSSL_ROOT_DIR="$deps_root/usr")
  echo "gpu_deps: the carried Debian packages unpacked in $deps_root ($(ls .deps/debs/*.deb | wc -l) .deb files)"
fi
if ! ls /usr/lib/x86_64-linux-gnu/libboost_program_options.* > /dev/null 2>&1 \
    && ! ls /usr/lib/libboost_program_options.* > /dev/null 2>&1; then
  if [[ -f $deps_root/usr/lib/x86_64-linux-gnu/libboost_program_options.a ]]; then
    ln -sf "$deps_root/usr/include" "$deps_root/boost/include"
    cp "$deps_root"/usr/lib/x86_64-linux-gnu/libboost_program_options.a "$deps_root/boost/lib/"
    dep_args+=(-DECO_BOOST_ROOT="$deps_root/boost")
    echo "gpu_deps: Boost.Program_options from the carried Debian packages"
  else
    echo "gpu_deps: no Boost.Program_options library and no .deps/debs/libboost*.deb: cannot build" >&2
    exit 2
  fi
fi
