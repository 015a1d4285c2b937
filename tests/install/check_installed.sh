#!/usr/bin/env bash
# check_installed.sh PREFIX WORK
# Runs the advroad installed under PREFIX (by cmake --install, check_install.sh, or
# unpacked from the Debian package, check_package.sh) from another folder, WORK/elsewhere:
#   1. its --help, and a kernel from the installed config/vehicle.yaml (found relative
#      to the program; the installed file is the one read: a broken copy is reported);
#   2. a short installed scenario (the city road's first bend, without the ego's own
#      files, so the defaults come from the installed config/) whose net and routes are
#      the installed sumo_nets/ ones, named relative to the scenario; its outputs.dir
#      (../out/<name>, as the bundled ones) is under the current folder, not in share/;
#   3. ADVROAD_DATA_DIR overriding the installed data folder.
set -eu
prefix=$1 work=$2
rm -rf "$work/elsewhere"
mkdir -p "$work/elsewhere"
data=$prefix/share/advroad advroad=$prefix/bin/advroad
cd "$work/elsewhere"
fail() { echo "FAIL: $*"; exit 1; }

for f in bin/advroad libexec/advroad/advroad-run libexec/advroad/advroad-kernel share/advroad/config/mpc.yaml \
         share/advroad/models/nndk_elu_3x16.json share/advroad/scenarios/city.yaml \
         share/advroad/sumo_nets/city.net.xml share/advroad/sumo_nets/city.rou.xml share/advroad/sumo_nets/make_roads.py; do
  [[ -e $prefix/$f ]] || fail "not installed: $f"
done
"$advroad" --help | grep -q "nn-certify" || fail "advroad --help does not list the subcommands"

# 1. The installed defaults, read from the installed tree.
"$advroad" kernel --kappa-max 0.1 --grid 11,11,11 --out k.bin >kernel.log 2>&1 || fail "kernel: $(cat kernel.log)"
cp "$data/config/vehicle.yaml" vehicle.yaml.orig
echo "not: [a vehicle" >"$data/config/vehicle.yaml"
set +e
out=$("$advroad" kernel --kappa-max 0.1 --grid 11,11,11 --out k2.bin 2>&1); code=$?
set -e
cp vehicle.yaml.orig "$data/config/vehicle.yaml"
[[ $code == 2 && $out == *"$data/config/vehicle.yaml"* ]] || fail "the installed vehicle.yaml is not the one read (exit $code): $out"
echo "ok: kernel from $data/config"

# 2. A short run on the installed network.
cat >"$data/scenarios/city-first-bend.yaml" <<'YAML'
name: city-first-bend
sumo:
  net: ../sumo_nets/city.net.xml
  routes: [../sumo_nets/city.rou.xml]
ego:
  route: [k0, k1, k2, k3, k4, k5, k6, k7]
end:
  edge: k2
  pos: 30
  time_limit_s: 60
outputs:
  dir: ../out/city-first-bend
  fcd: false
YAML
"$advroad" run "$data/scenarios/city-first-bend.yaml" --terminal dd-adaptive --horizon-s 2 >run.log 2>&1 ||
  fail "run: $(tail -5 run.log)"
[[ -s out/city-first-bend/metrics.json ]] || fail "run wrote no out/city-first-bend/metrics.json in the current folder"
[[ ! -e $data/out ]] || fail "run wrote into the installed data folder: $data/out"
echo "ok: $(grep -m1 "^city-first-bend" run.log)"

# 3. ADVROAD_DATA_DIR overrides the installed folder.
mkdir -p other/config
cp "$data/config/"*.yaml other/config/
echo "not: [a vehicle" >other/config/vehicle.yaml
set +e
out=$(ADVROAD_DATA_DIR=$PWD/other "$advroad" kernel --kappa-max 0.1 --grid 11,11,11 --out k3.bin 2>&1); code=$?
set -e
[[ $code == 2 && $out == *"$PWD/other/config/vehicle.yaml"* ]] || fail "ADVROAD_DATA_DIR is not the folder read (exit $code): $out"
echo "ok: ADVROAD_DATA_DIR=$PWD/other is read"
