#!/usr/bin/env bash
# Creates (if missing) the Python venv for the FMU tests at target/py-venv and installs the pinned
# tests/python/requirements.txt into it; `setup_venv.sh VENV REQUIREMENTS` does the same for another
# venv (the performance harness: target/bench-venv from bench/requirements.txt). Cached: the
# sha256 of the requirements file is kept in a stamp file in the venv, and pip only runs when it
# differs (or the venv is new or broken).
set -euo pipefail
cd "$(dirname "$0")/../.."

venv="${1:-target/py-venv}"
req="${2:-tests/python/requirements.txt}"
stamp="$venv/.requirements.sha256"
want="$(sha256sum "$req" | cut -d' ' -f1)"

# A venv whose interpreter no longer runs (e.g. the system python3 changed) is made anew.
if [[ -e "$venv" ]] && ! "$venv/bin/python" -c '' >/dev/null 2>&1; then
    echo "setup_venv: $venv is broken, recreating it" >&2
    rm -rf "$venv"
fi
if [[ ! -x "$venv/bin/python" ]]; then
    echo "setup_venv: creating $venv" >&2
    mkdir -p "$(dirname "$venv")"
    python3 -m venv "$venv"
fi

if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
    exit 0
fi

echo "setup_venv: installing $req into $venv" >&2
rm -f "$stamp"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-input -r "$req"
"$venv/bin/python" -m pip check --disable-pip-version-check >/dev/null
echo "$want" >"$stamp"
