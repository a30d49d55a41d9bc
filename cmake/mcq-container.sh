#!/usr/bin/env bash
# Container images of mcq_flight and mcq_sim, built FROM scratch out of the
# build tree (docs/containers.md): no registry is reachable on the project's
# machines, so each image is the binary, the libraries ldd resolves for it,
# the QoS profiles at <bin>/../share/mcq/mcq_qos.xml (where idl/dds/node.cpp
# looks) and, for the simulator, the shipped worlds.
#   cmake/mcq-container.sh build [BUILD_DIR [TAG]]   build localhost/mcq_flight:TAG and localhost/mcq_sim:TAG (TAG: latest)
#   cmake/mcq-container.sh check               say whether podman + runc can run here
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# runc: crun fails on these machines (docs/containers.md).
PODMAN=(podman --runtime runc)

log() { printf '[mcq container] %s\n' "$*" >&2; }
die() { log "error: $*"; exit 1; }

need_podman() {
  command -v podman >/dev/null 2>&1 ||
    die "podman is not installed (it is in cmake/debian-packages.txt: ./mcq setup)"
  command -v runc >/dev/null 2>&1 ||
    die "runc is not installed (it is in cmake/debian-packages.txt: ./mcq setup)"
}

# stage NAME BIN CONTEXT_SRC: rootfs + Containerfile into BUILD/container/TAG/NAME.
stage() {
  local name="$1" bin="$2" src="$3" ctx="$BUILD/container/$TAG/$1"
  [ -x "$bin" ] || die "missing $bin (build it first: ./mcq build)"
  rm -rf "$ctx"
  mkdir -p "$ctx/rootfs/opt/mcq/bin" "$ctx/rootfs/opt/mcq/share/mcq" "$ctx/rootfs/tmp" "$ctx/rootfs/dev/shm"
  chmod 1777 "$ctx/rootfs/tmp"
  cp "$bin" "$ctx/rootfs/opt/mcq/bin/"
  cp "$BUILD/share/mcq/mcq_qos.xml" "$ctx/rootfs/opt/mcq/share/mcq/"
  # Every library the binary needs, at the path ldd resolves (the dynamic
  # loader included); a library ldd cannot find is an error, not a surprise
  # at run time.
  local missing
  missing="$(ldd "$bin" | grep 'not found' || true)"
  [ -z "$missing" ] || die "$bin: libraries not found: $missing"
  ldd "$bin" | grep -o '/[^ ]*' | sort -u | while read -r lib; do
    cp -L --parents "$lib" "$ctx/rootfs/"
  done
  cp "$src/Containerfile" "$ctx/"
}

cmd_build() {
  BUILD="$(cd "${1:-$ROOT/build}" && pwd)"
  TAG="${2:-latest}"
  need_podman
  stage flight "$BUILD/bin/mcq_flight" "$ROOT/flight/container"
  stage sim "$BUILD/bin/mcq_sim" "$ROOT/simulator/container"
  mkdir -p "$BUILD/container/$TAG/sim/rootfs/opt/mcq/share/mcq/worlds"
  cp "$ROOT"/simulator/worlds/*.yaml "$BUILD/container/$TAG/sim/rootfs/opt/mcq/share/mcq/worlds/"
  for name in flight sim; do
    log "building localhost/mcq_$name:$TAG from $BUILD/container/$TAG/$name"
    # The binary's digest as a label: mcq_scenario --containers refuses an
    # image whose binary is not the one in the build tree (a stale image).
    local digest
    digest="$(sha256sum "$BUILD/bin/mcq_$name" | cut -d' ' -f1)"
    "${PODMAN[@]}" build --quiet --label "mcq.binary.sha256=$digest" -t "localhost/mcq_$name:$TAG" \
      -f "$BUILD/container/$TAG/$name/Containerfile" "$BUILD/container/$TAG/$name" >/dev/null
    log "localhost/mcq_$name:$TAG: $(du -sh "$BUILD/container/$TAG/$name/rootfs" | cut -f1) rootfs"
  done
}

cmd_check() {
  need_podman
  "${PODMAN[@]}" info >/dev/null 2>&1 || die "podman info fails: podman cannot run here"
  log "podman $(podman --version | awk '{print $3}') with runc: ok"
}

sub="${1:-}"
[ $# -gt 0 ] && shift
case "$sub" in
  build) cmd_build "$@" ;;
  check) cmd_check "$@" ;;
  *) sed -n '6,8p' "$0" | sed 's/^# \{0,1\}//'; [ -z "$sub" ] && exit 0; log "unknown command: $sub"; exit 2 ;;
esac
