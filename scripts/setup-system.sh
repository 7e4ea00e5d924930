#!/usr/bin/env bash
# Install the Debian packages listed in scripts/system-packages.txt that are missing.
# Idempotent and silent when everything is already installed. Without root or apt-get
# it prints one warning line naming the missing packages and carries on (exit 0).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list="${1:-$here/system-packages.txt}"

command -v dpkg-query >/dev/null 2>&1 || {
    echo "setup-system: no dpkg-query (not Debian?); skipping the system package check" >&2
    exit 0
}

missing=()
while IFS= read -r line || [[ -n "$line" ]]; do
    pkg="${line%%#*}"          # drop comments
    pkg="${pkg//[[:space:]]/}" # and whitespace
    [[ -z "$pkg" ]] && continue
    status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
    [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done <"$list"

((${#missing[@]} == 0)) && exit 0

if [[ "$(id -u)" -eq 0 ]] && command -v apt-get >/dev/null 2>&1; then
    echo "setup-system: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends --no-upgrade "${missing[@]}" >/dev/null
else
    echo "setup-system: WARNING: missing Debian packages (install them as root): ${missing[*]}" >&2
fi
