#!/usr/bin/env bash
# The README tour: runs every `sextant` command of README.md's ```sh blocks as written, in
# order, and checks each one's exit code (0, or N when its comment says `# exit N`: a command
# shown failing on purpose) and that each output file it names (-o, --kml, --plot, --nmea,
# --noise-toml, --keep) exists and is not empty.
#
#   bash tools/tour.sh [BIN]     (BIN: default target/release/sextant)
#
# The commands are read from the README itself, so the two cannot drift apart. They run in one
# scratch folder that links every top-level entry of the checkout (examples/, bench/, …) and
# has `shared` (../shared) beside it, so the README's relative paths work and every output
# stays in the scratch folder; `sextant` on PATH is BIN. Commands run by cargo (install, demo,
# tests, benches) are listed as skipped: .ci/run builds and runs those. Prints one pass/FAIL
# line per command and 'N passed, M failed, K skipped'; exits 1 when any command failed.
set -euo pipefail
cd "$(dirname "$0")/.."
REPO=$PWD
SHARED=$(cd "$REPO/../shared" 2>/dev/null && pwd) || { echo "tour: ../shared not found" >&2; exit 1; }
BIN=$(realpath "${1:-target/release/sextant}")
[[ -x $BIN ]] || { echo "tour: $BIN is not an executable (cargo build --release -p sextant-cli)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

root=$work/root
mkdir -p "$root" "$work/bin"
ln -s "$SHARED" "$work/shared"
ln -s "$BIN" "$work/bin/sextant"
for entry in "$REPO"/* "$REPO"/.[!.]*; do
  name=$(basename "$entry")
  case $name in target | out | .git) continue ;; esac
  ln -s "$entry" "$root/$name"
done

# The commands of the ```sh blocks, one per line, continuation lines joined.
mapfile -t commands < <(awk '
  /^```sh[[:space:]]*$/ { inside = 1; next }
  /^```/ { inside = 0; next }
  inside {
    line = $0
    if (line ~ /\\[[:space:]]*$/) { sub(/\\[[:space:]]*$/, "", line); pending = pending line; next }
    line = pending line; pending = ""
    sub(/^[[:space:]]+/, "", line)
    if (line != "") print line
  }' README.md)

# Files a command names as its outputs (after the first "#" nothing is an argument).
outputs() {
  local -a words
  read -ra words <<<"${1%%#*}"
  local i
  for ((i = 0; i + 1 < ${#words[@]}; i++)); do
    case ${words[i]} in -o | --output | --kml | --plot | --nmea | --noise-toml | --keep) echo "${words[i + 1]}" ;; esac
  done
}

passed=0 failed=0 skipped=0 n=0
for cmd in "${commands[@]}"; do
  n=$((n + 1))
  if [[ $cmd != sextant\ * ]]; then
    echo "skip $n: $cmd"
    skipped=$((skipped + 1))
    continue
  fi
  set +e
  (cd "$root" && PATH=$work/bin:$PATH bash -c "$cmd" >"$work/stdout" 2>"$work/stderr")
  rc=$?
  set -e
  expected=0
  [[ $cmd =~ \#.*exit\ ([0-9]+) ]] && expected=${BASH_REMATCH[1]}
  problem=""
  if ((rc != expected)); then
    problem="exit $rc, expected $expected"
  elif ((expected == 0)); then
    while read -r f; do
      [[ -z $f ]] && continue
      if [[ -d $root/$f ]]; then
        [[ -n $(ls -A "$root/$f") ]] || problem+="${problem:+; }$f is an empty folder"
      elif [[ ! -s $root/$f ]]; then
        problem+="${problem:+; }$f missing or empty"
      fi
    done < <(outputs "$cmd")
  fi
  if [[ -z $problem ]]; then
    echo "pass $n: $cmd"
    passed=$((passed + 1))
  else
    echo "FAIL $n: $cmd ($problem)"
    sed 's/^/    /' "$work/stderr" | tail -5
    failed=$((failed + 1))
  fi
done
echo "tour: $passed passed, $failed failed, $skipped skipped"
((failed == 0))
