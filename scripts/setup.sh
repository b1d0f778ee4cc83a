#!/usr/bin/env bash
# One idempotent set-up step for lexpol on Debian 12 (run as root, or with the system packages
# already present). Creates .venv/ in the repo root with the pinned dependencies and the lexpol
# package installed editable. Re-running is cheap: each stage is skipped when its stamp matches.
# Later stages (ROS 2 from PyPI, colcon build of ros_ws) extend this file; they do not replace it.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
VENV=$ROOT/.venv
STAMPS=$VENV/.lexpol-stamps

log() { printf '[setup] %s\n' "$*"; }

# 1. System packages: python3 with venv and headers, EGL/GL for headless MuJoCo rendering.
need_apt=()
python3 -c 'import venv, ensurepip' 2>/dev/null || need_apt+=(python3-venv)
command -v make >/dev/null || need_apt+=(make)
command -v git >/dev/null || need_apt+=(git)
ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1' || need_apt+=(libegl1)
ldconfig -p 2>/dev/null | grep -q 'libGL.so.1' || need_apt+=(libgl1)
if ((${#need_apt[@]})); then
  if [ "$(id -u)" -ne 0 ]; then
    echo "[setup] missing system packages: ${need_apt[*]} (run as root or apt-get install them)" >&2
    exit 1
  fi
  log "apt-get install ${need_apt[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${need_apt[@]}" python3-dev >/dev/null
fi

# 2. The venv with the pinned Python dependencies.
if [ ! -x "$VENV/bin/python" ]; then
  log "creating $VENV"
  python3 -m venv "$VENV"
fi
mkdir -p "$STAMPS"
lock_hash=$(sha256sum requirements.lock | cut -d' ' -f1)
if [ "$(cat "$STAMPS/python-deps" 2>/dev/null)" != "$lock_hash" ]; then
  log "installing pinned Python dependencies (requirements.lock; first time takes a few minutes)"
  "$VENV/bin/python" -m pip install -q --upgrade pip
  "$VENV/bin/python" -m pip install -q -r requirements.lock
  echo "$lock_hash" > "$STAMPS/python-deps"
fi

# 3. The lexpol library itself (editable, so the checkout is what runs).
if ! "$VENV/bin/python" -c 'import lexpol, sys; sys.exit(0 if lexpol.__file__.startswith(sys.argv[1]) else 1)' "$ROOT/training" 2>/dev/null; then
  log "installing lexpol (editable) from training/"
  "$VENV/bin/python" -m pip install -q --no-deps --no-build-isolation -e training
fi
log "ready: $VENV"
