#!/usr/bin/env bash
# Owns: the inspect timing harness (see benches/README.md, "inspect").
#
# Builds release, generates (and caches under target/bench-assets/) the reference asset with
# examples/gen_asset, then times `gltf-resample inspect IN --json -j N` for each N in
# JOBS_LIST: RUNS runs under /usr/bin/time after one untimed warm-up, reporting the median
# wall, user and system time and peak RSS. With OLD=BINARY, the same runs of that binary
# alternate with the new one's (old, new, old, new, ...), so both see the same machine
# load, and the table has a row for each. Prints a markdown table.
#
#   benches/inspect.sh                                  # the table, -j 1 and -j 2
#   OLD=/path/to/old/gltf-resample RUNS=3 benches/inspect.sh
#   IN=/work/bi-base/assets/ref-joint.gltf OLD=... JOBS_LIST=2 benches/inspect.sh  # a given file
#
# With INSTRUCTIONS=1, each build instead runs once at -j 1 under valgrind's cachegrind
# (--cache-sim=no) and the table gives its instruction count: the same on a loaded machine
# as on a quiet one, but ~50 times slower, so for a small asset (e.g. JOINTS=20).
#
#   JOINTS=20 INPUTS=joint INSTRUCTIONS=1 OLD=/path/to/old benches/inspect.sh
#
# Environment: JOINTS (500) KEYS (4800) SEED (1) INPUTS (channel|joint, default channel)
#   RUNS (3) JOBS_LIST ("1 2") OLD (none) INSPECT_ARGS (extra arguments, e.g. "--fps 24")
#   IN (an existing .gltf/.glb to time instead of the generated asset; nothing is generated)
#   INSTRUCTIONS (0; 1: instruction counts instead of times)
#
# The answers of two builds are compared by scripts/inspect-compare, not here.
# Exit status: 0 with a table; 1 if an inspect fails (its stderr is shown); 2 on a setup
# problem (missing /usr/bin/time, build failure, bad arguments).

set -euo pipefail

die() {
	echo "inspect.sh: $*" >&2
	exit 2
}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

case "${1:-}" in
"") ;;
-h | --help)
	sed -n '2,/^$/s/^# \{0,1\}//p' "$0"
	exit 0
	;;
*) die "unknown argument: $1 (try --help)" ;;
esac

JOINTS=${JOINTS:-500}
KEYS=${KEYS:-4800}
SEED=${SEED:-1}
INPUTS=${INPUTS:-channel}
RUNS=${RUNS:-3}
JOBS_LIST=${JOBS_LIST:-1 2}
TIME=/usr/bin/time
read -r -a EXTRA <<<"${INSPECT_ARGS:-}"

[[ $RUNS =~ ^[1-9][0-9]*$ ]] || die "RUNS must be a positive integer, not '$RUNS'"
for v in JOINTS KEYS SEED; do
	[[ ${!v} =~ ^[0-9]+$ ]] || die "$v must be a non-negative integer, not '${!v}'"
done
"$TIME" -f %e true >/dev/null 2>&1 || die "GNU time not found at $TIME (apt-get install time)"
[[ -z ${OLD:-} || -x $OLD ]] || die "OLD=$OLD is not an executable"

cargo build --release --quiet --bin gltf-resample --example gen_asset || die "cargo build failed"
NEW=$ROOT/target/release/gltf-resample
GEN=$ROOT/target/release/examples/gen_asset

ASSETS=$ROOT/target/bench-assets
stem="j${JOINTS}-k${KEYS}-s${SEED}-${INPUTS}"
if [[ -n ${IN:-} ]]; then
	[[ -f $IN ]] || die "IN=$IN is not a file"
	stem=$(basename "$IN")
	stem=${stem%.*}
else
	mkdir -p "$ASSETS"
	IN=$ASSETS/$stem.gltf
fi
if [[ $IN == "$ASSETS/$stem.gltf" ]] && [[ ! -e $IN || $GEN -nt $IN || ! -e $ASSETS/$stem.bin ]]; then
	echo "inspect.sh: generating $IN" >&2
	tmp="$ASSETS/.gen.$$"
	rm -rf "$tmp" && mkdir -p "$tmp"
	"$GEN" --joints "$JOINTS" --keys "$KEYS" --seed "$SEED" --inputs "$INPUTS" \
		-o "$tmp/$stem.gltf" >&2 || die "gen_asset failed"
	mv -f "$tmp/$stem.bin" "$ASSETS/" && mv -f "$tmp/$stem.gltf" "$IN" && rmdir "$tmp"
fi

# median < numbers (one a line) -> the median (mean of the middle two for an even count)
median() {
	sort -g | awk '{ v[NR] = $1 } END {
		if (NR == 0) { print "nan"; exit }
		if (NR % 2) printf "%.2f\n", v[(NR + 1) / 2]
		else printf "%.2f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

LOG=$(mktemp -d)
trap 'rm -rf "$LOG"' EXIT

# run NAME BINARY JOBS -> appends "wall user sys rss_kb" to $LOG/NAME-JOBS
run() {
	local name=$1 bin=$2 jobs=$3
	if ! "$TIME" -o "$LOG/t" -f "%e %U %S %M" "$bin" inspect "$IN" --json -j "$jobs" \
		"${EXTRA[@]}" >/dev/null 2>"$LOG/err"; then
		echo "inspect.sh: $bin inspect failed:" >&2
		cat "$LOG/err" >&2
		exit 1
	fi
	tail -n 1 "$LOG/t" >>"$LOG/$name-$jobs"
}

names=(new)
[[ -n ${OLD:-} ]] && names=(old new)
declare -A bin_of=([new]=$NEW [old]=${OLD:-})

if [[ ${INSTRUCTIONS:-0} == 1 ]]; then
	command -v valgrind >/dev/null || die "INSTRUCTIONS=1 needs valgrind (apt-get install valgrind)"
	echo "inspect --json -j 1 of $(basename "$IN"): instructions (valgrind --tool=cachegrind --cache-sim=no)"
	echo
	echo "| build | instructions |"
	echo "|---|---:|"
	for name in "${names[@]}"; do
		echo "inspect.sh: $name under cachegrind" >&2
		if ! valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
			"${bin_of[$name]}" inspect "$IN" --json -j 1 "${EXTRA[@]}" >/dev/null 2>"$LOG/err"; then
			echo "inspect.sh: ${bin_of[$name]} inspect failed:" >&2
			cat "$LOG/err" >&2
			exit 1
		fi
		refs=$(sed -n 's/.*I *refs: *//p' "$LOG/err" | tr -d ,)
		echo "| $name | $refs |"
	done
	exit 0
fi

for jobs in $JOBS_LIST; do
	[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "JOBS_LIST entries must be positive integers"
	for name in "${names[@]}"; do run "$name" "${bin_of[$name]}" "$jobs" >/dev/null; done # warm-up
	for name in "${names[@]}"; do : >"$LOG/$name-$jobs"; done
	for ((r = 1; r <= RUNS; r++)); do
		for name in "${names[@]}"; do
			echo "inspect.sh: $name -j $jobs run $r/$RUNS" >&2
			run "$name" "${bin_of[$name]}" "$jobs"
		done
	done
done

echo "inspect --json of $(basename "$IN") ($(nproc) cores, median of $RUNS; load at start: $(cut -d' ' -f1-3 /proc/loadavg))"
echo
echo "| build | -j | wall s | user s | sys s | peak RSS MB |"
echo "|---|---:|---:|---:|---:|---:|"
for jobs in $JOBS_LIST; do
	for name in "${names[@]}"; do
		f=$LOG/$name-$jobs
		w=$(cut -d' ' -f1 "$f" | median)
		u=$(cut -d' ' -f2 "$f" | median)
		s=$(cut -d' ' -f3 "$f" | median)
		m=$(cut -d' ' -f4 "$f" | median | awk '{ printf "%.0f", $1 / 1024 }')
		echo "| $name | $jobs | $w | $u | $s | $m |"
	done
done
