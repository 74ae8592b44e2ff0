#!/usr/bin/env bash
# Golden-output check: runs the README's example commands (and the inputs the tools scripts
# read) on the shared data and compares every output file, standard output, standard error and
# exit code with tools/golden/manifest.txt, as SHA-256 digests.
#
#   bash tools/golden.sh [--update] [BIN]     (BIN: default target/release/sextant)
#
# --update rewrites the manifest from BIN. Lines that report wall-clock timing or throughput
# are dropped before hashing (they differ from run to run, not from build to build); every
# other byte counts. Each command runs in its own empty scratch folder, which links `shared`
# (../shared) and `repo` (the checkout). Exits 1 listing every difference, 0 when all match.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
SHARED=$(cd "$REPO/../shared" 2>/dev/null && pwd) || { echo "golden: ../shared not found" >&2; exit 1; }
update=0
if [[ ${1:-} == --update ]]; then update=1; shift; fi
BIN=$(realpath "${1:-target/release/sextant}")
[[ -x $BIN ]] || { echo "golden: $BIN is not an executable (cargo build --release -p sextant-cli)" >&2; exit 1; }
MANIFEST=$REPO/tools/golden/manifest.txt
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Inputs are named through the links `shared` and `repo` in each scratch folder, so that file
# names written into outputs (a KML track's name, for one) do not depend on where the checkout is.
B=shared/data/broad/01_undisturbed_slow_rotation_A.csv
SIM=shared/data/gnss-ins-sim
WALK=shared/data/real/rtklibexplorer-walk_0827
GSI=shared/data/gnss/gsi-0759-3040-2005
KFG=$SIM/dev_city_outage/kf-gins
SHARED_DATA=shared/data
REPO_DIR=repo

# name | command line (run with bash in the scratch folder; S is the binary)
cases=(
  "attitude_ypr|\$S attitude --ypr-deg 102,20,14"
  "attitude_quat|\$S attitude --quat 0.6316,-0.0584,0.2017,0.7463"
  "attitude_dcm_json|\$S attitude --json --dcm 1,0,0,0,1,0,0,0,1"
  "geo_lla2ecef|\$S geo lla2ecef --lat-deg 45 --lon-deg -120 --alt-m 100"
  "geo_ecef2lla|\$S geo --json ecef2lla --x-m 6378137 --y-m 0 --z-m 0"
  "geo_ned|\$S geo ned --lat-deg 45.001 --lon-deg 7 --alt-m 10 --ref-lat-deg 45 --ref-lon-deg 7 --ref-alt-m 0"
  "geo_radii|\$S geo radii --lat-deg 45"
  "geo_gravity|\$S geo gravity --lat-deg 45 --alt-m 1000"
  "geo_mag|\$S geo mag --lat-deg 45 --lon-deg -120 --alt-m 100 --date 2026-12-13"
  "geo_geoid|\$S geo --json geoid --lat-deg 38.628155 --lon-deg -90.220845 --alt-m 100"
  "geo_mag_csv|printf 'lat_deg,lon_deg,alt_m,date\n45,-120,100,2026-06-01\n-33.9,18.4,0,2025-01-01\n' > p.csv && \$S geo mag --csv p.csv && \$S geo geoid --csv p.csv"
  "noise_density|\$S noise --density 0.01deg/s/rtHz --rate 100"
  "noise_arw|\$S noise --arw 0.03deg/rthr --time 100"
  "noise_sigma|\$S noise --sigma 0.1deg/s --rate 100"
  "noise_json|\$S noise --density 80ug/rtHz --rate 200 --json"
  "inspect|\$S inspect $B"
  "ahrs|\$S ahrs $B -o att.csv --frame enu"
  "ahrs_offline|\$S ahrs $B -o att.csv --offline"
  "ahrs_nomag|\$S ahrs $B -o att.csv --no-mag --lat-deg 52.3 --lon-deg 10.5 --year 2026"
  "ahrs_bench_config|\$S ahrs $B -o att.csv --config $REPO_DIR/bench/broad/broad.toml"
  "ins_walk_csv|\$S ins --profile pedestrian --imu $WALK/sextant-csv/imu.csv --gnss $WALK/sextant-csv/gnss.csv -o nav.csv --smooth --kml track.kml"
  "ins_walk_pos|\$S ins --profile pedestrian --imu $WALK/sextant-csv/imu.csv --gnss $WALK/gnss_1730_sf.pos -o nav.csv"
  "ins_city_smooth|\$S ins --gnss-ins-sim $SIM/dev_city_outage -o nav.csv --smooth --config $REPO_DIR/bench/gnss-ins/gnss-ins-sim.toml --truth gnss-ins-sim"
  "ins_climb|\$S ins --gnss-ins-sim $SIM/dev_climb_turns -o nav.csv --config $REPO_DIR/bench/gnss-ins/gnss-ins-sim.toml --truth gnss-ins-sim --drop-gnss 100:130"
  "ins_kf_gins|\$S ins --kf-gins $KFG/kf-gins.yaml -o nav.csv"
  "simulate_car|\$S simulate $REPO_DIR/examples/scenarios/car_tunnel.toml -o car --seed 1 && \$S ins --imu car/imu.csv --gnss car/gnss.csv --config $REPO_DIR/examples/configs/ins_car_tunnel.toml --smooth -o car/nav.csv --truth car/truth.csv"
  "simulate_drone|\$S simulate $REPO_DIR/examples/scenarios/drone_survey.toml -o drone --seed 2"
  "ins_car|\$S simulate $REPO_DIR/examples/scenarios/car_tunnel.toml -o car --seed 1 && \$S ins --imu car/imu.csv --gnss car/gnss.csv -o car/nav.csv --config $REPO_DIR/examples/configs/ins_car_tunnel.toml --truth car/truth.csv"
  "ins_drone|\$S simulate $REPO_DIR/examples/scenarios/drone_survey.toml -o drone --seed 2 && \$S ins --imu drone/imu.csv --gnss drone/gnss.csv -o drone/nav.csv --config $REPO_DIR/examples/configs/ins_drone_survey.toml --truth drone/truth.csv"
  "simulate_motion_def|\$S simulate --motion-def $SIM/dev_climb_turns/motion_def.csv --imu-grade industrial -o climb"
  "simulate_gnss_raw|\$S simulate $REPO_DIR/examples/scenarios/gnss_raw.toml -o raw --seed 3"
  "simulate_runs|\$S simulate $REPO_DIR/examples/scenarios/car_tunnel.toml -o mc --seed 5 --runs 3"
  "allan|\$S simulate $REPO_DIR/examples/scenarios/static_2h.toml -o static && \$S allan static/imu.csv -o allan.csv --report --noise-toml noise.toml && \$S allan static/imu.csv --columns gyr_z_rad_s --json && \$S allan static/imu.csv --kind hdev -o hdev.csv"
  "calibrate_mag|\$S calibrate mag $SHARED_DATA/real/hmc5883l-full-sphere/mag.csv -o mag-cal.toml"
  "calibrate_mag_2d|\$S simulate $REPO_DIR/examples/scenarios/mag_calibration.toml -o magsim --seed 4 && \$S calibrate mag magsim/mag.csv -o cal.toml && \$S calibrate mag magsim/mag.csv --2d -o cal2d.toml"
  "budget_ins|\$S budget ins --grade tactical --times 1,10,60,600,3600"
  "budget_ins_json|\$S budget ins --grade consumer --times 1,60 --json"
  "budget_serial|\$S budget serial --baud 115200 --framing 8N1 --messages VNINS@50,VNIMU@200"
  "budget_serial_fits|\$S budget serial --baud 921600 --framing 8N1 --messages VNINS@50,VNIMU@200"
  "budget_heading|\$S budget heading --baseline-m 1.0 --rel-pos-err-m 0.005"
  "budget_gnss|\$S budget gnss"
  "budget_rf|\$S budget rf --lna-gain-db 30"
  "spp|\$S spp --obs $GSI/07590920.05o --nav $GSI/07590920.05n -o pos.csv --nmea pos.nmea"
  "spp_readme|\$S spp --obs $GSI/07590920.05o --nav $GSI/07590920.05n -o pos.csv"
  "dgps|\$S spp --obs $GSI/07590920.05o --nav $GSI/30400920.05n --base $GSI/30400920.05o --base-pos -3978241.958,3382840.234,3649900.853 -o dgps.csv"
  "convert_ubx|\$S convert $WALK/gnss_1730.ubx -o walk.gpx && \$S convert $WALK/gnss_1730.ubx -o walk.csv && \$S convert $WALK/gnss_1730.ubx -o walk.kml"
  "rtk_readme|\$S rtk --rover $GSI/07590920.05o --base $GSI/30400920.05o --base-pos=-3978241.958,3382840.234,3649900.853 --nav $GSI/30400920.05n -o rtk.csv --pos-out rtk.pos"
  "convert_mcap|\$S convert $WALK/gnss_1730.ubx -o walk.mcap && \$S convert walk.mcap -o walk_from_mcap.csv"
  "spp_ubx|\$S spp --obs $WALK/gnss_1730.ubx --iono off -o walk_spp.csv"
  "convert_tracks|\$S convert $WALK/gnss_1730.ubx -o walk.gpx && \$S convert walk.gpx -o walk_from_gpx.csv && \$S convert $WALK/gnss_1730_sf.pos -o pos.kml --pos-heights msl --geoid-separation-m -21.387"
  "convert_nav|\$S simulate $REPO_DIR/examples/scenarios/car_tunnel.toml -o car --seed 1 && \$S convert car/truth.csv -o nav.nmea --talker GN --epoch 2024-08-27T17:30:00Z && \$S convert car/truth.csv -o nav.geojson && \$S convert car/truth.csv -o nav.mcap && \$S convert car/imu.csv -o imu.vnb --to vn-binary"
  "live_replay|\$S live -i file:$WALK/gnss_1730.ubx -o nmea=live.nmea"
  "demo|\$S demo"
)

# Drops the lines that report timing or throughput.
# The digest of one output file. An MCAP file's summary section lists its schemas and channels
# in hash-map order (the mcap crate's writer), which changes from run to run: only its data
# section (everything before the summary, located by the footer) is compared.
digest() {
  case $1 in
    *.mcap) python3 -c 'import hashlib,struct,sys; b=open(sys.argv[1],"rb").read(); s=struct.unpack_from("<Q",b,len(b)-28)[0]; print(hashlib.sha256(b[:s]).hexdigest()[:16])' "$1" ;;
    *) sha256sum <"$1" | cut -c1-16 ;;
  esac
}

untimed() { sed -E 's#/tmp/sextant-[a-z]+-[0-9]+#TMP#g' | grep -Eiv 'latency|_rate_hz|([0-9.]+ ?(ms|µs|us|ns|s) (wall|elapsed|run)|samples/s|rows/s|MB/s|MiB/s|elapsed|took [0-9]|throughput|in [0-9.]+ ?(ms|s)\b)' || true; }

out=$work/manifest.txt
: >"$out"
for c in "${cases[@]}"; do
  name=${c%%|*}
  cmd=${c#*|}
  dir=$work/run/$name
  mkdir -p "$dir"
  ln -s "$SHARED" "$dir/shared"
  ln -s "$REPO" "$dir/repo"
  set +e
  (cd "$dir" && S=$BIN bash -c "$cmd" >"$work/$name.stdout" 2>"$work/$name.stderr")
  rc=$?
  set -e
  {
    echo "$name exit $rc"
    echo "$name stdout $(sed "s#$work/run/$name#.#g; s#$SHARED#SHARED#g; s#$REPO#REPO#g" "$work/$name.stdout" | untimed | sha256sum | cut -c1-16)"
    echo "$name stderr $(sed "s#$work/run/$name#.#g; s#$SHARED#SHARED#g; s#$REPO#REPO#g" "$work/$name.stderr" | untimed | sha256sum | cut -c1-16)"
    (cd "$dir" && find . -type f | LC_ALL=C sort | while read -r f; do
      echo "$name file $f $(digest "$f")"
    done)
  } >>"$out"
done

if ((update)); then
  mkdir -p "$(dirname "$MANIFEST")"
  cp "$out" "$MANIFEST"
  echo "golden: wrote $(wc -l <"$MANIFEST") lines to tools/golden/manifest.txt"
  exit 0
fi
if diff -u "$MANIFEST" "$out" >"$work/diff"; then
  echo "golden: ${#cases[@]} commands, $(wc -l <"$out") digests, all identical"
else
  echo "golden: outputs differ from tools/golden/manifest.txt:" >&2
  grep '^[-+][a-z]' "$work/diff" >&2
  for n in $(grep '^[-+][a-z]' "$work/diff" | awk '{print substr($1,2)}' | sort -u); do
    echo "--- $n stderr:" >&2; head -5 "$work/$n.stderr" >&2
  done
  exit 1
fi
