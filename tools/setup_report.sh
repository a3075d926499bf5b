#!/usr/bin/env bash
# Creates tools/.venv, the Python environment of tools/report.py (FLIP, charts, report.html of
# `shadelab bench`), from tools/requirements-report.txt.
# Idempotent: prints nothing and installs nothing when the environment is already there; one line
# on stderr when it installs. On Debian, installs python3-venv (sudo when not root) if venv lacks it.
set -euo pipefail

tools="$(cd "$(dirname "$0")" && pwd)"
venv="$tools/.venv"
requirements="$tools/requirements-report.txt"
hash="$(sha256sum "$requirements" | cut -c1-16)"
stamp="$venv/.installed-$hash"

# The stamp alone is not enough: a Python upgrade leaves a venv whose interpreter no longer runs.
if [ -f "$stamp" ] && "$venv/bin/python" -c '' >/dev/null 2>&1; then
  exit 0
fi

echo "setup_report: installing $(basename "$requirements") into tools/.venv" >&2

make_venv() {
  rm -rf "$venv"
  python3 -m venv "$venv" >/dev/null 2>&1
}

if ! "$venv/bin/python" -m pip --version >/dev/null 2>&1; then
  if ! make_venv; then
    # Debian's python3 ships venv without ensurepip: that is python3-venv.
    if ! command -v apt-get >/dev/null 2>&1; then
      echo "setup_report: python3 -m venv failed and there is no apt-get to install python3-venv" >&2
      exit 1
    fi
    sudo_cmd=()
    [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends python3-venv >/dev/null
    if ! make_venv; then
      rm -rf "$venv"
      echo "setup_report: python3 -m venv $venv failed even with python3-venv installed" >&2
      exit 1
    fi
  fi
fi

rm -f "$venv"/.installed-*  # a failed install below must not leave an older stamp standing
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-input -r "$requirements"
touch "$stamp"
