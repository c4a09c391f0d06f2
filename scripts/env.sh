# scripts/env.sh -- the one environment every Allrun, script and test uses.
#
#   source scripts/env.sh
#
# It sources the etc/bashrc of the OpenFOAM v1912 *source* tree that
# scripts/setup unpacked (Debian's own /usr/share/openfoam/etc/bashrc is
# broken), puts the solvers rebuilt with safe flags and the project's library
# in front of Debian's, and activates the Python virtual environment.
# Debian's libraries (/usr/lib) stay the fallback for everything not rebuilt.

_drum_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)"
_drum_tree="$_drum_root/third_party/OpenFOAM-v1912"
if [ ! -f "$_drum_tree/etc/bashrc" ]; then
    echo "scripts/env.sh: $_drum_tree is missing: run scripts/setup first" >&2
    return 1 2>/dev/null || exit 1
fi
# Source through the real path: wmake records absolute paths in its
# dependency files, and the link differs from clone to clone.
_drum_tree="$(cd "$_drum_tree" && pwd -P)"

export USER="${USER:-$(id -un)}"
export DRUM_ROOT="$_drum_root"
_drum_opts="$-"
set +eu
# shellcheck disable=SC1091
source "$_drum_tree/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI
case "$_drum_opts" in *e*) set -e;; esac
case "$_drum_opts" in *u*) set -u;; esac

# The project's own binaries and libraries (v1912 does not search
# FOAM_USER_LIBBIN by itself, hence LD_LIBRARY_PATH).
export FOAM_USER_APPBIN="$_drum_root/platform/bin"
export FOAM_USER_LIBBIN="$_drum_root/platform/lib"
export PATH="$FOAM_USER_APPBIN:$FOAM_APPBIN:$PATH"
export LD_LIBRARY_PATH="$FOAM_USER_LIBBIN:$FOAM_LIBBIN:${LD_LIBRARY_PATH:-}"

if [ ! -x "$FOAM_APPBIN/twoPhaseEulerFoam" ]; then
    echo "scripts/env.sh: warning: no rebuilt twoPhaseEulerFoam in $FOAM_APPBIN;" \
         "run scripts/setup (Debian's own binary is miscompiled and is refused)" >&2
fi

if [ -x "$_drum_root/.venv/bin/python" ]; then
    export VIRTUAL_ENV="$_drum_root/.venv"
    export PATH="$VIRTUAL_ENV/bin:$PATH"
fi
# Headless plotting everywhere.
export MPLBACKEND=Agg

if [ -z "${DRUM_ENV_QUIET:-}" ] && [ -n "${PS1:-}" ]; then
    echo "drum-ktgf: OpenFOAM $WM_PROJECT_VERSION from $WM_PROJECT_DIR," \
         "solvers from $FOAM_APPBIN"
fi
unset _drum_root _drum_tree _drum_opts
