#!/usr/bin/env bash
# Install what a fresh Debian 12 machine lacks: the Debian packages in debian-packages.txt and a
# Python venv (.venv at the repository root) with the pinned versions of requirements.txt.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)

mapfile -t wanted < <(grep -v '^\s*#' "$here/debian-packages.txt" | grep -v '^\s*$')
missing=()
for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
    echo "deps: installing Debian packages: ${missing[*]}"
    sudo_cmd=""; [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi

# Debian's own python3: its venv module is what python3-venv provides.
venv="$root/.venv"
if [ ! -x "$venv/bin/python" ]; then
    echo "deps: creating $venv"
    /usr/bin/python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q --disable-pip-version-check -r "$here/python/requirements.txt"
"$venv/bin/pip" install -q --disable-pip-version-check --no-deps -e "$here/python"
echo "deps: ok"
