#!/usr/bin/env bash
# SIV set-up, the README's first command: installs the Debian 12 packages that are missing (needs root or
# sudo; non-interactive; does nothing when all are there), configures and builds a Release build in
# build/, makes the sample CT (share/sample/cranium.nrrd) and runs SIV's main job on it: siv demo renders
# the default illustration of the sample CT into siv-demo/.
# Extra CMake arguments may be given in SIV_CMAKE_ARGS (CI passes -DSIV_WERROR=ON).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  cmake g++ make pkg-config python3 git
  libeigen3-dev zlib1g-dev libbz2-dev libpng-dev libtiff-dev libcli11-dev nlohmann-json3-dev
  catch2 libbenchmark-dev
  libcairo2-dev libpugixml-dev libqpdf-dev poppler-utils librsvg2-bin ghostscript qpdf inkscape mupdf-tools
  fonts-dejavu-core
  clang-14 libclang-rt-14-dev
  libglfw3-dev libimgui-dev libepoxy-dev libegl-dev xvfb xauth libgl1-mesa-dri mesa-utils
  invesalius-examples
  libgdcm-dev python3-pydicom python3-numpy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=()
  [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${SIV_CMAKE_ARGS:-}
cmake --build build -j"$(nproc)"

if [ ! -f share/sample/cranium.nrrd ] || [ tools/make_sample_ct.py -nt share/sample/cranium.nrrd ]; then
  /usr/bin/python3 tools/make_sample_ct.py
fi

echo
build/cli/siv info share/sample/cranium.nrrd
echo
# SIV's main job: segment the sample CT and render the default illustration (PNG, PDF, SVG) into siv-demo/.
build/cli/siv demo siv-demo --force
