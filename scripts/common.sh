# Shared by setup.sh and fuzz.sh (sourced, not run): the Debian 12 packages the project builds with, and the
# steps both scripts take before configuring.

project_packages=(g++ cmake ninja-build pkg-config zlib1g-dev libembree-dev libtbb-dev libopenimageio-dev
                  libopencolorio-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev libgtest-dev
                  libopenvdb-dev libnanovdb-dev libboost-iostreams-dev)
# The sanitizer and fuzz build (preset asan) uses clang; libclang-rt-14-dev holds libFuzzer and the sanitizer
# runtimes (libfuzzer-14-dev is not needed).
clang_packages=(clang-14 libclang-rt-14-dev)

# install_missing LABEL PACKAGE...: apt-get installs those of the packages that are not installed yet.
install_missing() {
  local label="$1" p
  shift
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "$label: installing ${missing[*]}" >&2
  local sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

# forget_non_clang_cache BUILD_DIR: a build folder configured with another compiler (an older gcc asan build)
# cannot switch to clang in place, so its cache goes.
forget_non_clang_cache() {
  local cache="$1/CMakeCache.txt"
  if [ -f "$cache" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++-14' "$cache"; then
    rm -rf "$1/CMakeCache.txt" "$1/CMakeFiles"
  fi
}
