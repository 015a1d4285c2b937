#!/usr/bin/env bash
# check_package.sh CPACK BUILD WORK VERSION
# Builds the Debian package of BUILD (cpack -G DEB, into WORK/deb; no rebuild: the
# build's programs and nets as they are) and checks it with dpkg-deb:
#   1. advroad_VERSION_amd64.deb, package advroad, version VERSION, architecture amd64;
#   2. Depends: names the Debian package of every shared library a program of the
#      package links (readelf -d's NEEDED, resolved by ldd, owner by dpkg -S) and
#      sumo-tools (SUMO's XML schemas), and nothing else;
#   3. its files are under usr/: the programs in usr/bin and usr/libexec/advroad, the
#      data folder usr/share/advroad (config, models, scenarios, the networks with
#      their sources);
#   4. unpacked into WORK/root (dpkg-deb -x), its advroad runs from another folder with
#      its data found relative to itself (check_installed.sh on WORK/root/usr).
set -eu
cpack=$1 build=$2 work=$3 version=$4
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
(cd "$build" && "$cpack" -G DEB -B "$work/deb") >"$work/cpack.log" 2>&1 || fail "cpack: $(tail -5 "$work/cpack.log")"
deb=$work/deb/advroad_${version}_amd64.deb
[[ -f $deb ]] || fail "cpack wrote no $deb: $(ls "$work/deb")"

# 1. Name, version, architecture.
for field in Package:advroad Version:$version Architecture:amd64; do
  value=$(dpkg-deb --field "$deb" "${field%%:*}")
  [[ $value == "${field#*:}" ]] || fail "${field%%:*} is '$value', not '${field#*:}'"
done
echo "ok: $(basename "$deb"): $(dpkg-deb --field "$deb" Package Version Architecture | tr '\n' ' ')"

# 3. The files (before 2: the programs are read from the unpacked package).
dpkg-deb --contents "$deb" | awk '{print $6}' | sed 's|^\./||' >"$work/contents.txt"
outside=$(grep -v -e '^usr/' -e '^$' "$work/contents.txt" || true)
[[ -z $outside ]] || fail "files outside usr/: $outside"
for f in usr/bin/advroad usr/libexec/advroad/advroad-run usr/libexec/advroad/advroad-kernel \
         usr/share/advroad/config/mpc.yaml usr/share/advroad/config/vehicle.yaml \
         usr/share/advroad/models/nndk_elu_3x16.json usr/share/advroad/scenarios/city.yaml \
         usr/share/advroad/scenarios/country.yaml usr/share/advroad/sumo_nets/city.net.xml \
         usr/share/advroad/sumo_nets/city.rou.xml usr/share/advroad/sumo_nets/city.nod.xml \
         usr/share/advroad/sumo_nets/city.edg.xml usr/share/advroad/sumo_nets/make_roads.py; do
  grep -qx "$f" "$work/contents.txt" || fail "not in the package: $f"
done
echo "ok: $(grep -c -v '/$' "$work/contents.txt") files under usr/"
dpkg-deb -x "$deb" "$work/root"

# 2. Depends against what the programs link.
depends=$(dpkg-deb --field "$deb" Depends | tr ',' '\n' | sed -E 's/\(.*\)//; s/^ +//; s/ +$//' | sort -u)
owner() {  # the Debian package owning a library, under either of usrmerge's names
  local lib=$1 path pkg
  for path in "$lib" "$(realpath "$lib")" "${lib#/usr}" "/usr${lib#/usr}"; do
    pkg=$(dpkg -S "$path" 2>/dev/null | head -1 | cut -d: -f1)
    [[ -n $pkg ]] && echo "$pkg" && return 0
  done
  return 1
}
needed=""
for program in "$work/root/usr/bin/advroad" "$work/root/usr/libexec/advroad/"*; do
  map=$(ldd "$program")
  for lib in $(readelf -d "$program" | sed -nE 's/.*\(NEEDED\).*\[(.*)\]/\1/p'); do
    path=$(awk -v l="$lib" '$1 == l && $3 ~ /^\// {print $3}' <<<"$map")
    [[ -n $path ]] || fail "$(basename "$program"): ldd does not resolve $lib"
    pkg=$(owner "$path") || fail "$(basename "$program"): $path ($lib) belongs to no Debian package"
    needed+="$pkg"$'\n'
  done
done
needed=$(printf '%s' "$needed" | sort -u)
missing=$(comm -23 <(echo "$needed") <(echo "$depends"))
extra=$(comm -13 <( (echo "$needed"; echo sumo-tools) | sort -u) <(echo "$depends"))
[[ -z $missing ]] || fail "Depends lacks the package(s) of linked libraries: $(echo $missing) (Depends: $(echo $depends))"
[[ -z $extra ]] || fail "Depends names package(s) no program links: $(echo $extra)"
echo "ok: Depends: $(echo $depends)"

# 4. The unpacked programs find their data relative to themselves.
"$here/check_installed.sh" "$work/root/usr" "$work"
