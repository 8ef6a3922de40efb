#!/usr/bin/env bash
# dem-arches.sh: arches in a DEM packing. Pours N spheres onto a frozen disordered base in LAMMPS
# (Debian's `lammps`, bench/lammps/pour_tap.in: gran/hooke/history), settles, taps once, settles,
# imports the tapped packing with arches-import (contacts from the geometry at several tolerances,
# and from LAMMPS's own pair list), analyses each import, and prints one table against the
# Mehta–Barker packings of a store (docs/results.md, "Arches in a DEM packing").
#
#   scripts/dem-arches.sh [--work DIR] [--n 2200] [--seed 1] [--mu 0.5] [--vtap 0.5] [--mb-db data/famQ/arches.db]
#                         [--diameters 1.0,1.2]
#
# --diameters D1,D2,...: the mobile spheres in equal shares of these diameters (the base keeps
# diameter 1), a polydisperse packing (docs/results.md, "Arches in a polydisperse DEM packing");
# its default work directory is $TMPDIR/arches-dem-d<D1>-<D2>...
# LAMMPS runs on one core for a few minutes (≈ 800 000 steps at N = 2200; 1 333 000 and 7 min with
# --diameters 1.0,1.2).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work= n=2200 seed=1 mu=0.5 vtap=0.5 mb_db=$root/data/famQ/arches.db diameters=
while (($#)); do
  case $1 in
    --work) work=$2 ;; --n) n=$2 ;; --seed) seed=$2 ;; --mu) mu=$2 ;; --vtap) vtap=$2 ;; --mb-db) mb_db=$2 ;;
    --diameters) diameters=$2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "dem-arches.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
  shift 2
done
if [[ -z $work ]]; then
  work=${TMPDIR:-/tmp}/arches-dem
  [[ -n $diameters ]] && work+=-d${diameters//,/-}
fi
pour_args=()
[[ -n $diameters ]] && pour_args+=(--diameters "$diameters")
build=${ARCHES_BUILD_DIR:-$root/build}
imp=$build/importer/arches-import ana=$build/analyzer/arches-analyzer lmp=${LMP:-lmp}
[[ -x $imp && -x $ana ]] || { echo "dem-arches.sh: build first (scripts/build.sh)" >&2; exit 2; }
command -v "$lmp" >/dev/null || { echo "dem-arches.sh: no LAMMPS ('$lmp'): apt-get install lammps" >&2; exit 2; }
mkdir -p "$work"
work=$(realpath "$work")

if [[ ! -s $work/tapped-pairs.dump ]]; then
  /usr/bin/python3 "$root/bench/lammps/make_pour.py" "$work/pour.data" --n "$n" --seed "$seed" "${pour_args[@]}"
  echo "[dem] LAMMPS: pour, settle, tap, settle ..." >&2
  (cd "$work" && "$lmp" -in "$root/bench/lammps/pour_tap.in" -var data pour.data -var mu "$mu" -var vtap "$vtap" \
    -log lammps.log -screen none)
  grep -E '^(POURED|TAPPED)' "$work/lammps.log" >&2
fi

args=()
variant() {  # label, then arches-import options
  local label=$1 name
  shift
  name=$(echo "$label" | tr -c 'a-zA-Z0-9.\n' '-')
  "$imp" "$work/tapped.dump" --base-type 2 --overwrite -o "$work/$name.pb" "$@" >"$work/$name.jsonl"
  "$ana" analyze -i "$work/$name.pb" -o "$work/$name.json"
  args+=(--label "$label" --import-report "$work/$name.jsonl" --analysis "$work/$name.json" --dump "$work/tapped.dump")
}
for t in 1e-6 1e-4 1e-3 1e-2; do variant "geometry, tolerance $t" --contact-tolerance "$t"; done
variant "geometry 1e-6, friction nearest" --contact-tolerance 1e-6 --friction nearest
variant "LAMMPS pair list" --contacts "$work/tapped-pairs.dump"
mb=()
if [[ -s $mb_db ]]; then
  for p in phi0.560 phi0.580 phi0.595; do mb+=(--mb-run "famQ-s1-$p"); done
  mb+=(--mb-db "$mb_db")
fi
/usr/bin/python3 "$root/scripts/dem-summary.py" "${args[@]}" "${mb[@]}"
