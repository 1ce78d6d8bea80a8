#!/usr/bin/env bash
# Set up chrepair on a fresh Debian machine: system libraries, a virtualenv
# in .venv, and the package with the tested versions of its dependencies
# (constraints.txt).  `setup.sh test` also installs what the tests need:
# pytest, Playwright, dask[distributed] and Debian's chromium (the browser the
# batch report is tested in; `playwright install` cannot download one here).
set -euo pipefail
cd "$(dirname "$0")/.."
# gcc and the headers build the detector's compiled loops (chrepair/symmetry/_scan.c)
SYSTEM_PACKAGES="libusb-1.0-0 libgl1 libegl1 libgomp1 gcc libc6-dev python3-dev"
EXTRAS=""
if [ "${1:-}" = test ]; then
    SYSTEM_PACKAGES="$SYSTEM_PACKAGES chromium"
    EXTRAS="[test]"
fi
missing=""
for pkg in $SYSTEM_PACKAGES; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing="$missing $pkg"
done
if [ -n "$missing" ]; then
    if [ "$(id -u)" = 0 ]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing
fi
PYTHON=${PYTHON:-python3}
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -c constraints.txt -e ".$EXTRAS"
