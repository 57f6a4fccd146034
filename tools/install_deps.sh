#!/usr/bin/env bash
# Installs everything Singulate needs to build, test and run, from Debian's packages.
# Idempotent: re-running installs nothing new. Needs root (re-runs itself with sudo if
# it can; otherwise tells you what to run).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libbullet-dev libbullet-extras-dev     # Bullet, incl. the double-precision build (bullet-float64)
  libeigen3-dev libpcl-dev libopencv-dev
  libosmesa6-dev                         # offscreen OpenGL (llvmpipe) for the Kinect renderer
  liburdfdom-dev libassimp-dev liborocos-kdl-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev                          # MuJoCo 2.2.2 for the peer benchmark (benchmarks/mujoco.cmake)
  python3 python3-matplotlib             # report figures (tools/*.py)
  clang libclang-rt-14-dev               # the 'fuzz' preset: libFuzzer, AddressSanitizer, UBSan
  slurm-wlm munge                        # the 'slurm' tests start a single-node cluster
  chromium                               # report.html's test loads it in headless Chromium
)

if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    exec sudo bash "$0" "$@"
  fi
  echo "install_deps.sh needs root to run apt-get. Run as root:  bash $0" >&2
  exit 1
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps.sh: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "install_deps.sh: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
