#!/usr/bin/env bash
# Rebuilds the committed seed corpora of the new fuzz targets (fuzz/corpus/<target>/) from
# small slices of the shared data (../shared/data) and of the repository's test files. Run
# from the repository root. A seed whose target reads several formats starts with a selector
# byte (see each target's source); the gnss-ins-sim seed is its files joined by NUL bytes.
# Inputs fuzzing found failing are kept as `found_*` next to the seeds.
set -euo pipefail
shared=../shared/data
io=crates/sextant-io/tests/data
c=fuzz/corpus
rows() { head -n "$1" "$2"; }
seed() { # seed TARGET NAME SELECTOR(octal or '') FILE LINES
    mkdir -p "$c/$1"
    { [ -n "$3" ] && printf "\\$3"; rows "$5" "$4"; } >"$c/$1/$2"
}
for t in sensor_csv nav_csv rtklib_pos track convert_read rinex_obs rinex_nav kf_gins \
    gnss_ins_sim toml_config replay ubx_obs ubx_sfrbx; do
    # Inputs that made a target fail once (`found_*`, each with a regression test) stay.
    [ -d "$c/$t" ] && find "$c/$t" -type f ! -name 'found_*' -delete
done

seed sensor_csv broad '' "$shared/broad/01_undisturbed_slow_rotation_A.csv" 12
seed sensor_csv walk_imu '' "$shared/real/rtklibexplorer-walk_0827/sextant-csv/imu.csv" 12
seed sensor_csv mag_gauss '' "$shared/real/hmc5883l-full-sphere/mag.csv" 12
seed sensor_csv units '' "$io/synthetic_units.csv" 12
seed sensor_csv crlf '' "$io/synthetic_crlf.csv" 12

seed nav_csv imu 000 "$io/nav_input/walk_imu.csv" 12
seed nav_csv gnss 001 "$shared/real/rtklibexplorer-walk_0827/sextant-csv/gnss.csv" 8
seed nav_csv truth 002 "$io/nav_input/walk_gnss.csv" 8
seed nav_csv heading 003 "$io/nav_input/walk_gnss.csv" 4
seed nav_csv open_imu 004 "$shared/real/rtklibexplorer-walk_0827/sextant-csv/imu.csv" 8
seed nav_csv open_gnss 005 "$io/nav_input/walk_gnss.csv" 8

for f in walk walk_dms walk_ecef walk_utc walk_week; do
    seed rtklib_pos "$f" 000 "$io/nav_input/$f.pos" 40
done
seed rtklib_pos spp_msl 001 "$io/A_spp_klob_saas_0759.pos" 40

# Tracks in the shapes the readers accept (GPX track, KML gx:Track, GeoJSON LineString).
gpx='<?xml version="1.0"?><gpx version="1.1" creator="x"><trk><trkseg><trkpt lat="40.0967" lon="-105.1472"><ele>1580.0</ele><time>2025-08-28T17:30:39Z</time></trkpt><trkpt lat="40.0968" lon="-105.1471"><ele>1580.5</ele><time>2025-08-28T17:30:40Z</time></trkpt></trkseg></trk></gpx>'
kml='<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2" xmlns:gx="http://www.google.com/kml/ext/2.2"><Document><Placemark><gx:Track><when>2025-08-28T17:30:39Z</when><when>2025-08-28T17:30:40Z</when><gx:coord>-105.1472 40.0967 1580.0</gx:coord><gx:coord>-105.1471 40.0968 1580.5</gx:coord></gx:Track></Placemark><Placemark><LineString><coordinates>-105.1 40.1 1580 -105.2 40.2 1581</coordinates></LineString></Placemark></Document></kml>'
geojson='{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"times":["2025-08-28T17:30:39Z","2025-08-28T17:30:40Z"]},"geometry":{"type":"LineString","coordinates":[[-105.1472,40.0967,1580.0],[-105.1471,40.0968,1580.5]]}},{"type":"Feature","geometry":{"type":"Point","coordinates":[-105.1,40.1]}}]}'
mkdir -p "$c/track" "$c/convert_read"
printf '\000%s' "$gpx" >"$c/track/gpx"
printf '\001%s' "$kml" >"$c/track/kml"
printf '\002%s' "$geojson" >"$c/track/geojson"
printf '\004%s' "$gpx" >"$c/convert_read/gpx"
printf '\005%s' "$kml" >"$c/convert_read/kml"
printf '\006%s' "$geojson" >"$c/convert_read/geojson"

seed convert_read raw_nmea 000 "$io/protocols/nmea_sentences.txt" 30
seed convert_read vn_ascii 000 "$io/vectornav/device_lines.txt" 20
seed convert_read sensor_csv 001 "$shared/real/rtklibexplorer-walk_0827/sextant-csv/imu.csv" 10
seed convert_read nav_csv 002 "$shared/real/rtklibexplorer-walk_0827/sextant-csv/gnss.csv" 10
seed convert_read pos 003 "$io/nav_input/walk.pos" 30
seed convert_read inferred 007 "$io/nav_input/walk.pos" 30
mkdir -p "$c/convert_read"
{ printf '\000'; head -c 3000 "$shared/real/rtklibexplorer-walk_0827/gnss_1730.ubx"; } \
    >"$c/convert_read/raw_ubx"
{ printf '\000'; head -c 3000 "$shared/protocols/vectornav/mixed_stream.bin"; } \
    >"$c/convert_read/raw_mixed"

for f in 07590920.05o rinex_multi.24o 07590920.05d rinex_multi.24d; do
    seed rinex_obs "$f" '' "$io/$f" 80
    rows 80 "$io/$f" | gzip -9n >"$c/rinex_obs/$f.gz"
done
for f in 07590920.05n rinex_multi.24n; do
    seed rinex_nav "$f" '' "$io/$f" 60
    rows 60 "$io/$f" | gzip -9n >"$c/rinex_nav/$f.gz"
done

kf=$io/nav_input/kf_gins
seed kf_gins yaml 000 "$kf/kf-gins.yaml" 200
seed kf_gins yaml_city 000 "$shared/gnss-ins-sim/dev_city_outage/kf-gins/kf-gins.yaml" 200
seed kf_gins imu 001 "$kf/imu.txt" 10
seed kf_gins gnss 002 "$kf/gnss.txt" 10
seed kf_gins nav 003 "$kf/KF_GINS_Navresult.nav" 10

mkdir -p "$c/gnss_ins_sim"
sim=$io/nav_input/gnss_ins_sim
first=1
for f in time.csv gyro-0.csv accel-0.csv mag-0.csv gps_time.csv gps-0.csv gps_visibility.csv \
    ref_pos.csv ref_vel.csv ref_att_euler.csv; do
    [ $first = 1 ] || printf '\000'
    first=0
    rows 6 "$sim/$f"
done >"$c/gnss_ins_sim/small"

for f in examples/configs/*.toml; do
    seed toml_config "ins_$(basename "$f" .toml)" 000 "$f" 400
done
seed toml_config ahrs_broad 001 bench/broad/broad.toml 400
for f in examples/scenarios/*.toml; do
    seed toml_config "scenario_$(basename "$f" .toml)" 002 "$f" 400
done
seed toml_config motion_def 003 "$shared/gnss-ins-sim/dev_city_outage/motion_def.csv" 20

mkdir -p "$c/replay"
head -c 4000 "$shared/real/rtklibexplorer-walk_0827/gnss_1730.ubx" >"$c/replay/ubx"
cp "$io/protocols/nmea_sentences.txt" "$c/replay/nmea"
head -c 4000 "$shared/protocols/vectornav/mixed_stream.bin" >"$c/replay/vn_mixed"
# A raw recording: magic, then (ns u64 LE, length u32 LE, bytes) per chunk.
{
    printf 'SXRAW01\n'
    printf '\000\312\232\073\000\000\000\000\006\000\000\000$GPGGA'
    printf '\000\224\065\167\000\000\000\000\003\000\000\000,,*'
} >"$c/replay/recording"

# mcap_read: small MCAP files as `sextant convert` writes them, one per chunk compression
# (needs a built `sextant`: SEXTANT=path, default target/debug/sextant).
S=${SEXTANT:-target/debug/sextant}
mkdir -p "$c/mcap_read"
find "$c/mcap_read" -type f ! -name 'found_*' -delete
"$S" convert "$io/vectornav/mixed_stream.bin" -o "$c/mcap_read/mixed_zstd.mcap" --rate-hz 100 --quiet
"$S" convert "$io/vectornav/mixed_stream.bin" -o "$c/mcap_read/mixed_lz4.mcap" --rate-hz 100 --mcap-compression lz4 --quiet
"$S" convert "$io/protocols/ubx_pyubx2.ubx" -o "$c/mcap_read/ubx_none.mcap" --mcap-compression none --quiet
# UBX observation logs: the walk's first 16 kB (RXM-RAWX, RXM-SFRBX, NAV-PVT frames).
mkdir -p "$c/ubx_obs"
head -c 16000 "$shared/real/rtklibexplorer-walk_0827/gnss_1730.ubx" >"$c/ubx_obs/walk_head"
# RXM-SFRBX payloads of the walk, after a week-hint byte (2300 + 81): G32's LNAV subframes
# and E07's I/NAV pages, each satellite's in log order.
mkdir -p "$c/ubx_sfrbx"
python3 - "$shared/real/rtklibexplorer-walk_0827/gnss_1730.ubx" "$c/ubx_sfrbx" <<'PY'
import struct, sys
data, out = open(sys.argv[1], "rb").read(), sys.argv[2]
seeds = {(0, 32, 0): "gps_g32", (2, 7, 1): "galileo_e07"}
found = {k: bytearray([81]) for k in seeds}
i = 0
while i + 8 <= len(data):
    if data[i] != 0xB5 or data[i + 1] != 0x62:
        i += 1
        continue
    n = struct.unpack_from("<H", data, i + 4)[0]
    p = data[i + 6:i + 6 + n]
    if (data[i + 2], data[i + 3]) == (0x02, 0x13) and (p[0], p[1], p[2]) in found:
        found[(p[0], p[1], p[2])] += p
    i += 8 + n
for k, name in seeds.items():
    open(f"{out}/{name}", "wb").write(bytes(found[k]))
PY
