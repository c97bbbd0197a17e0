#!/usr/bin/env bash
# Installs every Debian 12 package that hullmap's build and tests need.
# Idempotent and non-interactive: packages already present are not fetched again,
# and the package lists are refreshed only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev        # linear algebra everywhere
  libceres-dev         # non-linear least squares (calibration, fitting, bundle adjustment)
  libopencv-dev        # image processing, calibration, OpenCV calibration files
  libpng-dev libjpeg-dev libtiff-dev  # image files, coded with the formats' own libraries
  nlohmann-json3-dev   # rig files and reports
  libcli11-dev         # the command line
  libgtest-dev libgmock-dev libbenchmark-dev
  opencv-doc           # real stereo checkerboard images with OpenCV's reference calibration (a test)
  libpcl-dev           # depth-map fusion: normals, outlier removal, k-d trees
  libcgal-dev          # surface reconstruction (GPL: the reason hullmap is GPL-3.0-or-later)
  libopenmesh-dev      # mesh cleanup and quadric decimation
  python3-open3d       # the meshing peer that bench mesh runs beside hullmap
  colmap               # the structure-from-motion peer that slam is compared with (scripts/peers/colmap_poses.py)
  libtinygltf-dev libstb-dev  # glTF export (tinygltf's header includes stb_image)
  libboost-graph-dev   # texturing's view selection: Boykov-Kolmogorov max-flow
  chromium             # the review page's tests open it in headless Chromium
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

# Node.js and npm run the Khronos glTF-Validator in the tests. A machine
# may have them from elsewhere (NodeSource's nodejs carries its own npm):
# Debian's are installed only where there is no npm at all.
if ! command -v npm >/dev/null 2>&1; then missing+=(nodejs npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-dependencies: all ${#packages[@]} packages present"
else
  echo "install-dependencies: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# npm packages, pinned by their lock files, into the source tree (ignored by git).
validator=$(dirname "$0")/gltf-validator
if [ ! -d "$validator/node_modules/gltf-validator" ]; then
  echo "install-dependencies: installing the glTF-Validator (npm)"
  npm ci --prefix "$validator" --no-audit --no-fund
fi
# three.js, which hullmap review copies beside each page, and puppeteer-core,
# which drives Chromium in the page's tests (it downloads no browser).
review_page=$(dirname "$0")/review-page
if [ ! -d "$review_page/node_modules/three" ] || [ ! -d "$review_page/node_modules/puppeteer-core" ]; then
  echo "install-dependencies: installing three.js and puppeteer-core (npm)"
  npm ci --prefix "$review_page" --no-audit --no-fund
fi
