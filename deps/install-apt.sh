#!/usr/bin/env bash
# Install the Debian packages listed in a file (default: deps/apt.txt beside this script), but
# only those that are missing: when everything is installed it does nothing, without
# `apt-get update`. Needs root (or sudo) only when something has to be installed.
set -euo pipefail

list="${1:-$(dirname "$0")/apt.txt}"
mapfile -t packages < <(sed -e 's/#.*//' -e 's/[[:space:]]\+//g' -e '/^$/d' "$list")

missing=()
for pkg in "${packages[@]}"; do
  status="$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)"
  if [[ "$status" != "installed" ]]; then
    missing+=("$pkg")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "apt: all ${#packages[@]} packages of $list are installed, skipping apt-get"
  exit 0
fi

sudo=()
if [[ "$(id -u)" -ne 0 ]]; then
  sudo=(sudo)
fi
echo "apt: installing ${#missing[@]} missing packages: ${missing[*]}"
"${sudo[@]}" apt-get update
"${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y --no-install-recommends "${missing[@]}" </dev/null
