#!/usr/bin/env bash
# Installs the Debian 12 packages flatcut needs to build, test, fuzz and benchmark.
# Used by README's first command, by .ci/run and by docker/Dockerfile's build stage.
# Run as root (or through sudo). Idempotent: packages already present are left alone.
set -euo pipefail

packages=(
  build-essential cmake git pkg-config
  libopenmesh-dev           # halfedge topology of the cleaned mesh
  libeigen3-dev             # sparse solvers for flattening
  libsuitesparse-dev libopenblas-dev  # CHOLMOD's supernodal Cholesky on BLAS, for the large pieces
  libpolyclipping-dev       # Clipper: the seam allowance's polygon offsetting
  libdxflib-dev             # dxflib: the DXF files
  libcairo2-dev fonts-dejavu-core  # cairo and its font: the tiled PDF
  libnest2d-dev libnlopt-cxx-dev   # libnest2d and the optimiser (nlopt.hpp) it needs: the marker's nesting
  libcgal-dev               # CGAL's constrained Delaunay triangulation: the scaffold that keeps outlines apart
  libboost-dev libssl-dev   # the HTTP service (Boost.Beast)
  libcpprest-dev            # the HTTP client of the service's C++ tests
  zlib1g-dev                # CRC-32 of the job store's entries
  libhiredis-dev redis-server # the job queue replicas share on Redis, and the real Redis its tests start
  nlohmann-json3-dev        # JSON documents at the edges (CLI, server)
  libprotobuf-dev protobuf-compiler
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev # libFuzzer targets and the sanitizer build
  python3
  librsvg2-bin python3-ezdxf  # tests read the SVG and DXF patterns back with real readers
  poppler-utils               # ... and the PDF (pdfinfo, pdftoppm)
  python3-numpy python3-shapely # the independent recomputation of every metric (tests/check)
  curl wrk                    # the service's curl session and its load benchmark
  nodejs                      # the JS client's tests (node --test)
  nginx python3-yaml          # the deployment's proxy, run for real, and the compose file's test
  chromium chromium-driver python3-selenium python3-pil  # the web viewer's test in a real browser
)
# The OpenAPI validator comes from the npm registry. Debian's npm, unless a Node.js that bundles its own
# npm (and conflicts with Debian's) is installed already.
command -v npm >/dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
