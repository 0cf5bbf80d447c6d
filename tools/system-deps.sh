#!/bin/sh
# What netspec needs from the operating system, installed when missing (make run / make test
# and .ci/run call this first):
#   graphviz       the `dot` program behind `netspec render` to svg/png/pdf
#   python3-venv   virtual environments (ensurepip) on Debian/Ubuntu
#   EGL + Mesa     MuJoCo's offscreen rendering for `netspec run --video` (MUJOCO_GL=egl)
#   nodejs + npm   the YAML language server the editor test drives (make test only)
# On Debian/Ubuntu it installs them with apt-get (as root, or through sudo); elsewhere it says
# what to install and stops.
set -eu
PY=${PY:-python3}
need=""
command -v dot >/dev/null 2>&1 || need="$need graphviz"
command -v npm >/dev/null 2>&1 || need="$need nodejs npm"
"$PY" -c "import ensurepip" >/dev/null 2>&1 || need="$need python3-venv"
if command -v ldconfig >/dev/null 2>&1; then
  ldconfig -p 2>/dev/null | grep -q 'libEGL.so.1' || need="$need libegl1"
  ldconfig -p 2>/dev/null | grep -q 'libEGL_mesa' || need="$need libegl-mesa0 libgl1-mesa-dri"
fi
[ -z "$need" ] && exit 0
if command -v apt-get >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then SUDO=""; elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "netspec needs:$need (apt-get install$need, as root)" >&2; exit 1
  fi
  echo "installing:$need" >&2
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q $need
else
  echo "netspec needs:$need" >&2
  echo "  macOS: brew install graphviz (EGL is not needed: MuJoCo renders with CGL);" >&2
  echo "  other systems: your package manager's graphviz, Python venv and EGL/Mesa packages" >&2
  exit 1
fi
