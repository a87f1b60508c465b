#!/bin/sh
# Installs the Debian packages lutra needs, when they are missing.
# As root it runs apt-get; otherwise it prints the exact apt-get line and fails.
# Usage: scripts/deps.sh [host|cross|peer|fuzz|firmware|all]   (default: host)
set -u
what=${1:-host}
host_pkgs="pkg-config libopenexr-dev openexr libstb-dev libcmocka-dev zlib1g-dev"
cross_pkgs="qemu-user gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf gcc-i686-linux-gnu libcmocka-dev:arm64 libcmocka-dev:armhf libcmocka-dev:i386"
peer_pkgs="libosmesa6-dev"
# clang and its compiler-rt (libFuzzer, ASan, UBSan runtimes) for make fuzz
fuzz_pkgs="clang libclang-rt-dev"
# bare-metal Cortex-M toolchain, newlib (rdimon semihosting) and the MPS2 board for make firmware-test
firmware_pkgs="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
case "$what" in
  host) pkgs=$host_pkgs ;;
  cross) pkgs=$cross_pkgs ;;
  peer) pkgs=$peer_pkgs ;;
  fuzz) pkgs="$host_pkgs $fuzz_pkgs" ;;
  firmware) pkgs="$host_pkgs $firmware_pkgs" ;;
  all) pkgs="$host_pkgs $cross_pkgs $peer_pkgs $fuzz_pkgs $firmware_pkgs" ;;
  *) echo "deps.sh: unknown set '$what' (expected host, cross, peer, fuzz, firmware or all)" >&2; exit 2 ;;
esac
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
need_arch=""
for p in $missing; do
  case "$p" in *:*) a=${p#*:}; dpkg --print-foreign-architectures | grep -qx "$a" || need_arch="$need_arch $a" ;; esac
done
if [ "$(id -u)" != 0 ]; then
  echo "lutra needs these Debian packages:$missing" >&2
  for a in $need_arch; do echo "  sudo dpkg --add-architecture $a" >&2; done
  echo "  sudo apt-get update && sudo apt-get install -y$missing" >&2
  exit 1
fi
echo "deps.sh: installing$missing" >&2
for a in $need_arch; do dpkg --add-architecture "$a"; done
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null || { echo "deps.sh: apt-get update failed" >&2; exit 1; }
apt-get install -y -q $missing >/dev/null || { echo "deps.sh: apt-get install$missing failed" >&2; exit 1; }
