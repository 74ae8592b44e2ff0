# Sourced by the live dashboard benchmarks: with $BIN set, prepares the shared walk as a live
# replay (IMU as a VectorNav binary stream, GNSS as NMEA) in a temporary $work (removed on
# exit) and sets `run`, the arguments of its as-fast-as-possible GNSS/INS replay.
WALK=../shared/data/real/rtklibexplorer-walk_0827
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$BIN" convert "$WALK/sextant-csv/imu.csv" -o "$work/imu.vnb" >/dev/null
"$BIN" live --replay "$WALK/gnss_1730.ubx" -o "nmea=$work/walk.nmea" 2>/dev/null
printf 'align_min_speed_m_s = 0.8\n' >"$work/walk.toml"
run=(live --ins --config "$work/walk.toml" --replay "$work/imu.vnb" "$work/walk.nmea" -o "csv=$work/out.csv")
