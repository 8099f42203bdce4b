#!/usr/bin/env bash
# Installs the Debian (bookworm) packages hppm needs to build, test and run, if missing.
# Used by the README commands, .ci/run and docker/Dockerfile: the one set-up step.
#   HPPM_DEPS=runtime     only what hppmd/hppm need at run time (the container's runtime stage)
#   HPPM_DEPS=sanitizers  the extra for the sanitizer lanes (.ci/sanitizers.sh): clang and
#                         its runtime libraries (libFuzzer)
set -euo pipefail

build_pkgs=(cmake make g++ pkg-config git
            nlohmann-json3-dev libspdlog-dev libyaml-cpp-dev libpng-dev
            cyclonedds-dev cyclonedds-tools
            libgtest-dev libgmock-dev libbenchmark-dev libompl-dev librsvg2-bin
            clang-format-14)
runtime_pkgs=(libddsc0debian libspdlog1.10 libfmt9 libyaml-cpp0.7 libpng16-16)
sanitizer_pkgs=(clang-14 libclang-rt-14-dev)

case "${HPPM_DEPS:-build}" in
  runtime) pkgs=("${runtime_pkgs[@]}") ;;
  sanitizers) pkgs=("${sanitizer_pkgs[@]}") ;;
  *) pkgs=("${build_pkgs[@]}") ;;
esac

missing=()
for p in "${pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#pkgs[@]} Debian packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
