#!/usr/bin/env bash
# Whole-day multi-GNSS SPP (GPS + Galileo) against RTKLIB 2.4.3 and the demo5 fork, built and
# timed in the same run. Same settings everywhere: single frequency (GPS L1 C/A, Galileo E1),
# 15° mask, broadcast Klobuchar ionosphere, Saastamoinen troposphere, broadcast ephemerides.
#
#   bash bench/spp/day.sh [target/release/sextant]
#
# Data: full days of 30 s IGS/EUREF observations (Hatanaka + gzip) with their broadcast
# navigation files, as stored in the test resources of github.com/georust/rinex (commit
# below); $SPP_DAY_DATA may name a folder that already holds them. Reference coordinates: each
# file's header APPROX POSITION (for these permanent stations the network's published
# coordinates, cm-level; the SPP errors scored are metres).
# RTKLIB: branch rtklib_2.4.3 of github.com/tomojitakasu/RTKLIB and branch demo5 of
# github.com/rtklibexplorer/RTKLIB ($RTKLIB_SRC / $RTKLIB_DEMO5_SRC: existing checkouts),
# rnx2rtkp built with each one's own makefile. RTKLIB cannot read Hatanaka files, so it is
# given the decompressed RINEX (decompression not timed); Sextant reads the .crx.gz and .rnx.gz
# files as they are, so its time includes gzip and Hatanaka decoding.
# Time: CPU seconds (user + sys) of the whole process, the least of $REPEAT runs (default 3);
# with INSTRUCTIONS=1 also each program's instruction count on the first station-day
# (valgrind --tool=callgrind, independent of the machine's load; slow).
# Needs python3 with numpy and hatanaka (python3 -m pip install numpy hatanaka==2.8.1).
# Writes bench/spp/day_results.md.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
sextant=${1:-$root/target/release/sextant}
[ -x "$sextant" ] || (cd "$root" && cargo build --release -p sextant-cli)
repeat=${REPEAT:-3}
work=$(mktemp -d "${TMPDIR:-/tmp}/sextant-spp-day.XXXXXX")
trap 'rm -rf "$work"' EXIT
python3 -c 'import hatanaka, numpy' || {
    echo "day.sh: needs python3 -m pip install numpy hatanaka==2.8.1" >&2
    exit 1
}

# station-day prefix : navigation file suffixes
days=(
    "ESBC00DNK_R_20201770000:MN"
    "NYA100NOR_S_20241240000:GN,EN"
    "NYA100NOR_S_20241270000:GN,EN"
    "NYA100NOR_S_20241280000:GN,EN"
)
data=${SPP_DAY_DATA:-}
if [ -z "$data" ]; then
    git clone -q --filter=blob:none --no-checkout https://github.com/georust/rinex "$work/georust"
    git -C "$work/georust" checkout -q 95c3d35ec1bafdbbcd9138029c7010cbd081e5a8 -- \
        $(for d in "${days[@]}"; do
            p=${d%%:*}
            echo "test_resources/CRNX/V3/${p}_01D_30S_MO.crx.gz"
            for n in $(echo "${d#*:}" | tr , ' '); do echo "test_resources/NAV/V3/${p}_01D_$n.rnx.gz"; done
        done)
    data=$work/data
    mkdir -p "$data"
    cp "$work"/georust/test_resources/CRNX/V3/* "$work"/georust/test_resources/NAV/V3/* "$data/"
fi

build() { # name, source folder or "", git URL, branch
    local name=$1 src=$2
    if [ -z "$src" ]; then
        git clone -q --depth 1 --branch "$4" "$3" "$work/src-$name"
        src=$work/src-$name
    fi
    mkdir -p "$work/$name"
    cp -r "$src/src" "$src/app" "$work/$name/"
    (cd "$work/$name/app/consapp/rnx2rtkp/gcc" && make -s rnx2rtkp LDLIBS="-lm -lrt" >/dev/null 2>&1)
    echo "$work/$name/app/consapp/rnx2rtkp/gcc/rnx2rtkp"
}
rtk243=$(build rtklib243 "${RTKLIB_SRC:-}" https://github.com/tomojitakasu/RTKLIB rtklib_2.4.3)
demo5=$(build demo5 "${RTKLIB_DEMO5_SRC:-}" https://github.com/rtklibexplorer/RTKLIB demo5)

# rnx2rtkp options (everything else at RTKLIB's defaults).
printf '%s\n' pos1-posmode=single pos1-frequency=l1 pos1-elmask=15 pos1-ionoopt=brdc \
    pos1-tropopt=saas pos1-navsys=9 pos1-sateph=brdc out-solformat=xyz >"$work/spp.conf"

cpu() { # out-file, command...: least CPU time (user + sys, s) of $repeat runs
    local out=$1 best="" t
    shift
    for _ in $(seq "$repeat"); do
        /usr/bin/time -f "%U %S" -o "$work/time" "$@" >/dev/null 2>"$work/stderr" || {
            cat "$work/stderr" >&2
            exit 1
        }
        t=$(awk '{print $1 + $2}' "$work/time")
        best=$(echo "$t $best" | awk '{print ($2 == "" || $1 < $2) ? $1 : $2}')
    done
    echo "$best" >"$out"
}

rows=$work/rows
: >"$rows"
: >"$work/times"
for d in "${days[@]}"; do
    p=${d%%:*}
    obs=$data/${p}_01D_30S_MO.crx.gz
    navs=()
    for n in $(echo "${d#*:}" | tr , ' '); do navs+=("$data/${p}_01D_$n.rnx.gz"); done
    ref=$(set +o pipefail; zcat "$obs" | grep -m1 'APPROX POSITION XYZ' | awk '{print $1 "," $2 "," $3}')
    # Plain RINEX for RTKLIB.
    python3 -c 'import hatanaka, sys; hatanaka.decompress_on_disk(sys.argv[1])' "$obs"
    rnx=$data/${p}_01D_30S_MO.rnx
    plain=()
    for n in "${navs[@]}"; do
        gzip -dkf "$n"
        plain+=("${n%.gz}")
    done
    nav_list=$(IFS=,; echo "${navs[*]}")
    cpu "$work/t_sextant" "$sextant" spp --obs "$obs" --nav "$nav_list" --constellations G,E \
        -o "$work/$p.sextant.csv" --quiet
    cpu "$work/t_243" "$rtk243" -k "$work/spp.conf" -o "$work/$p.rtklib243.pos" "$rnx" "${plain[@]}"
    cpu "$work/t_demo5" "$demo5" -k "$work/spp.conf" -o "$work/$p.demo5.pos" "$rnx" "${plain[@]}"
    echo "$p $(cat "$work/t_sextant") $(cat "$work/t_243") $(cat "$work/t_demo5")" >>"$work/times"
    if [ "${INSTRUCTIONS:-0}" = 1 ] && [ ! -e "$work/instructions" ]; then
        for run in "sextant:$sextant spp --obs $obs --nav $nav_list --constellations G,E -o $work/i.csv --quiet" \
            "rtklib243:$rtk243 -k $work/spp.conf -o $work/i.pos $rnx ${plain[*]}" \
            "demo5:$demo5 -k $work/spp.conf -o $work/i.pos $rnx ${plain[*]}"; do
            # shellcheck disable=SC2086 # the command line is split on purpose
            valgrind --tool=callgrind --callgrind-out-file=/dev/null ${run#*:} >/dev/null 2>"$work/vg"
            echo "${run%%:*} $(grep -o 'Collected : [0-9]*' "$work/vg" | awk '{print $3}')" >>"$work/instructions"
        done
    fi
    (cd "$work" && python3 "$root/bench/spp/day_score.py" "$ref" "$p" \
        "$p.sextant.csv" "$p.rtklib243.pos" "$p.demo5.pos") >>"$rows"
    rm -f "$rnx" "${plain[@]}"
done

{
    echo "# Whole-day SPP, GPS + Galileo ($(date -u +%Y-%m-%d), bench/spp/day.sh)"
    echo
    echo "Errors against each station's header position (m), every epoch with a fix; 2880 epochs"
    echo "per day (30 s). Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)."
    echo
    echo "| station-day | solution | fixes | H RMS | V RMS | H 95 % | V 95 % |"
    echo "|---|---|---|---|---|---|---|"
    cat "$rows"
    echo
    echo "CPU time of the whole process (user + sys, s, least of $repeat runs); Sextant reads"
    echo ".crx.gz + .rnx.gz, RTKLIB the decompressed RINEX:"
    echo
    echo "| station-day | Sextant | RTKLIB 2.4.3 | demo5 | Sextant / 2.4.3 |"
    echo "|---|---|---|---|---|"
    awk '{printf "| %s | %.2f | %.2f | %.2f | %.2f |\n", $1, $2, $3, $4, $2 / $3}' "$work/times"
    if [ -e "$work/instructions" ]; then
        echo
        echo "Instructions executed on ${days[0]%%:*} (callgrind):"
        echo
        awk '{printf "- %s: %.3g\n", $1, $2}' "$work/instructions"
    fi
} | tee "$root/bench/spp/day_results.md"
