#!/usr/bin/env bash
# Installs the Debian packages nanoteleop needs, and only the missing ones.
# Idempotent: when everything is present it only runs dpkg-query and returns in well under a second.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev            # Eigen 3.4 (header-only linear algebra)
  libsundials-dev          # SUNDIALS 6.4 (CVODE) — only simulation/ uses it
  libceres-dev             # Ceres 2.1 — only identification uses it; Jet tests for the force laws
  cyclonedds-dev cyclonedds-tools   # Cyclone DDS 0.10 C API + idlc — only the transport module
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libcivetweb-dev          # CivetWeb 1.15: the browser view's HTTP/WebSocket server (liveview/ only)
  libjs-three              # three.js r111, served by the browser view from /usr/share/javascript/three
  chromium                 # headless browser of the browser view's test (tests/liveview, skipped without it)
  libzip-dev               # JPK .jpk-force files are ZIP archives (identification/ only)
  python3 python3-matplotlib       # plots; optional at run time (a warning if missing)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The browser view's test drives Chromium with puppeteer-core (npm), installed into tests/liveview/node_modules
# (ignored by git) from tests/liveview/package.json. Debian's npm comes with Debian's nodejs; a machine whose
# nodejs already brings npm keeps it.
if ! command -v npm >/dev/null 2>&1 && ! command -v node >/dev/null 2>&1; then
  missing+=(npm)
fi
install_puppeteer() {
  local dir
  dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/tests/liveview"
  if [[ ! -f "$dir/node_modules/puppeteer-core/package.json" ]] && command -v npm >/dev/null 2>&1; then
    echo "install-deps: installing puppeteer-core into $dir/node_modules" >&2
    # Without the npm registry (an offline machine) the browser test is skipped, saying so; nothing else needs it.
    PUPPETEER_SKIP_DOWNLOAD=1 npm install --prefix "$dir" --no-audit --no-fund --loglevel=error >&2 ||
      echo "install-deps: could not install puppeteer-core (no npm registry?): the browser view's test will be skipped" >&2
  fi
}

if ((${#missing[@]} == 0)); then
  install_puppeteer
  exit 0
fi

echo "install-deps: installing missing Debian packages: ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
install_puppeteer
