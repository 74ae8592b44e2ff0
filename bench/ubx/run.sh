#!/usr/bin/env bash
# u-blox raw input against RTKLIB 2.4.3 on the shared walk log:
#   1. builds RTKLIB 2.4.3's convbin and rnx2rtkp (branch rtklib_2.4.3 of
#      github.com/tomojitakasu/RTKLIB, or the checkout in $RTKLIB_SRC) in a scratch folder;
#   2. `sextant spp --obs gnss_1730.ubx` straight from the log (its own ephemerides);
#   3. `sextant convert gnss_1730.ubx -o walk.rnx` (RINEX 3.04 walk.rnx + walk.nav), and
#      SPP of those files by Sextant and by RTKLIB's rnx2rtkp (so RTKLIB reads our files);
#   4. RTKLIB's own convbin conversion of the log and its SPP, for reference;
#   5. every solution against the receiver's NAV-PVT, and against the first.
# Same settings everywhere: GPS + Galileo, 15° mask, no ionosphere model (the 134 s log has
# no Klobuchar page), Saastamoinen troposphere.
#
#   bash bench/ubx/run.sh [target/debug/sextant]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sextant=${1:-$root/target/debug/sextant}
log=$root/../shared/data/real/rtklibexplorer-walk_0827/gnss_1730.ubx
work=$(mktemp -d "${TMPDIR:-/tmp}/sextant-ubx-bench.XXXXXX")
trap 'rm -rf "$work"' EXIT

src=${RTKLIB_SRC:-}
if [ -z "$src" ]; then
    git clone -q --depth 1 --branch rtklib_2.4.3 https://github.com/tomojitakasu/RTKLIB "$work/rtklib"
    src=$work/rtklib
fi
# Build in a copy (outside the repository); rnx2rtkp without the IERS/gfortran library.
tree=$work/tree
mkdir -p "$tree"
cp -r "$src/src" "$src/app" "$tree/"
(cd "$tree/app/consapp/convbin/gcc" && make -s >/dev/null 2>&1)
(cd "$tree/app/consapp/rnx2rtkp/gcc" && make -s rnx2rtkp LDLIBS="-lm -lrt" >/dev/null 2>&1)
convbin=$tree/app/consapp/convbin/gcc/convbin
rnx2rtkp=$tree/app/consapp/rnx2rtkp/gcc/rnx2rtkp

cat > "$work/spp.conf" <<'CONF'
pos1-posmode       =single
pos1-elmask        =15
pos1-ionoopt       =off
pos1-tropopt       =saas
pos1-navsys        =9
pos1-sateph        =brdc
CONF

"$sextant" spp --obs "$log" --iono off --constellations G,E -o "$work/sextant_ubx.csv" --quiet
"$sextant" convert "$log" -o "$work/walk.rnx" --quiet
"$sextant" spp --obs "$work/walk.rnx" --nav "$work/walk.nav" --iono off --constellations G,E \
    -o "$work/sextant_rinex.csv" --quiet
"$rnx2rtkp" -k "$work/spp.conf" -o "$work/rtklib_our_rinex.pos" "$work/walk.rnx" "$work/walk.nav" 2>/dev/null
"$convbin" -r ubx -od -os -o "$work/convbin.obs" -n "$work/convbin.nav" "$log" >/dev/null 2>&1
"$rnx2rtkp" -k "$work/spp.conf" -o "$work/rtklib_convbin.pos" "$work/convbin.obs" "$work/convbin.nav" 2>/dev/null

echo "ephemerides: sextant $(grep -c '^[GEJC][0-9][0-9] ' "$work/walk.nav"), convbin $(grep -c '^[GEJC][0-9][0-9] ' "$work/convbin.nav")"
cd "$work"
python3 "$root/bench/ubx/navpvt_compare.py" "$log" sextant_ubx.csv sextant_rinex.csv \
    rtklib_our_rinex.pos rtklib_convbin.pos
