#!/usr/bin/env bash
# pysph_install.sh -- build the peer code PySPH 1.0b2 into its own virtual environment.
#
# What:  a venv at ${PYSPH_DIR:-<repo>/target/peers/pysph}/venv holding pysph==1.0b2, numpy and
#        matplotlib, plus a private HOME ($PYSPH_DIR/home) for PySPH's generated-code cache.
# Why:   the speed-against-error report runs PySPH next to sphale (scripts/peers/pysph_run.py);
#        keeping it in target/ (git-ignored) leaves the system python and the repo untouched.
# How long: ~5 min on 2 cores. PySPH publishes no binary wheel, so pip compiles its
#        Cython/C++ extensions from the sdist. Idempotent: a second run returns at once.
# Needs: python3 with the venv module, g++ with OpenMP (libgomp), access to the pip registry.
#        Cython 3 builds it (pip picks it); pinning "cython<3" does not.
# Output: the last line printed is the venv's python path. Run PySPH with
#        HOME=$PYSPH_DIR/home so that its ~/.pysph code cache stays inside the env.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
DIR=${PYSPH_DIR:-$ROOT/target/peers/pysph}
PY_SYS=${PYTHON:-python3}
VPY=$DIR/venv/bin/python
STAMP=$DIR/.installed-pysph-1.0b2

check() {
    HOME="$DIR/home" "$VPY" -c \
        "import pysph, numpy, matplotlib; from pysph.base import nnps; assert pysph.__version__ == '1.0b2'" \
        >/dev/null 2>&1
}

if [[ -f $STAMP && -x $VPY ]] && check; then
    echo "PySPH 1.0b2 already installed in $DIR" >&2
    echo "$VPY"
    exit 0
fi

mkdir -p "$DIR/home"
[[ -x $VPY ]] || "$PY_SYS" -m venv "$DIR/venv"
export PIP_CACHE_DIR="$DIR/pip-cache"
"$VPY" -m pip install -q --upgrade pip setuptools wheel
"$VPY" -m pip install -q numpy matplotlib "pysph==1.0b2"
check || { echo "PySPH import check failed in $DIR" >&2; exit 1; }
HOME="$DIR/home" "$VPY" -c "import pysph; print('pysph', pysph.__version__, 'ok')" >&2
touch "$STAMP"
echo "$VPY"
