#!/usr/bin/env bash
# check_install.sh CMAKE BUILD WORK
# Installs BUILD into WORK/prefix (cmake --install) and runs check_installed.sh on it.
set -eu
cmake=$1 build=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
"$cmake" --install "$build" --prefix "$work/prefix" >"$work/install.log"
exec "$(dirname "$0")/check_installed.sh" "$work/prefix" "$work"
