#!/usr/bin/env bash
# Owns: alternating A/B timing, and instruction counts, of builds of one kernel
# (examples/kernel_rate.rs; see benches/README.md).
#
# criterion's figures from minutes apart cannot tell two builds apart on a machine whose
# speed drifts. This runs `BIN MODE KERNEL REPS` for each BIN in turn, ROUNDS times, and
# prints per build the median and range of M samples/s, then the median of each round's
# ratio to the first build. With --instructions it instead counts instructions per sample
# with cachegrind (valgrind), which does not drift: (count at 12 passes - count at
# 2 passes) / (10 x samples per pass).
#
#   benches/kernel_ab.sh ROUNDS MODE KERNEL BIN [BIN...]
#   benches/kernel_ab.sh --instructions MODE KERNEL BIN [BIN...]
#   benches/kernel_ab.sh 7 sample rotation-log old/kernel_rate target/release/examples/kernel_rate
#
# MODE: sample | build; KERNEL: rotation-log | vec3 (as kernel_rate takes them). An older
# commit's binary: build examples/kernel_rate.rs in a worktree of it, with this commit's
# examples/kernel_rate.rs and benches/common/tracks.rs copied in (the library calls they
# make have not changed since 2026-12-14). Exit status: 0 with the figures; 1 if a run
# fails; 2 on bad arguments.

set -euo pipefail

die() {
	echo "kernel_ab.sh: $*" >&2
	exit 2
}

count=false
if [[ ${1:-} == --instructions ]]; then
	count=true
	shift
	[[ $# -ge 3 ]] || die "usage: kernel_ab.sh --instructions MODE KERNEL BIN [BIN...]"
	MODE=$1 KERNEL=$2
	shift 2
else
	[[ $# -ge 4 ]] || die "usage: kernel_ab.sh ROUNDS MODE KERNEL BIN [BIN...]"
	ROUNDS=$1 MODE=$2 KERNEL=$3
	shift 3
	[[ $ROUNDS =~ ^[1-9][0-9]*$ ]] || die "ROUNDS must be a positive integer, not '$ROUNDS'"
fi
for b in "$@"; do
	[[ -x $b ]] || die "not an executable: $b"
done
# Passes per timed run: about a second of work in either mode.
case $MODE in
sample) REPS=2000 ;;
build) REPS=800 ;;
*) die "MODE must be sample or build, not '$MODE'" ;;
esac

if $count; then
	command -v valgrind >/dev/null || die "--instructions needs valgrind (apt-get install valgrind)"
	refs() {
		valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
			"$1" "$MODE" "$KERNEL" "$2" 2>&1 >/dev/null | awk '/I *refs/ {gsub(",", "", $NF); print $NF}'
	}
	for b in "$@"; do
		samples=$("$b" "$MODE" "$KERNEL" 1 | sed -n 's/.*(\([0-9]*\) samples.*/\1/p')
		lo=$(refs "$b" 2) hi=$(refs "$b" 12)
		[[ -n $samples && -n $lo && -n $hi ]] || { echo "kernel_ab.sh: $b failed" >&2; exit 1; }
		echo "$b: $(((hi - lo) / 10 / samples)) instructions per sample ($MODE $KERNEL)"
	done
	exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((r = 0; r < ROUNDS; r++)); do
	line=""
	for b in "$@"; do
		rate=$("$b" "$MODE" "$KERNEL" "$REPS" | sed -n 's/.*: \([0-9.]*\) M samples.*/\1/p')
		[[ -n $rate ]] || { echo "kernel_ab.sh: $b failed" >&2; exit 1; }
		line="$line $rate"
	done
	echo "$line" >>"$work/rates"
done
python3 - "$work/rates" "$@" <<'PY'
import statistics, sys
rows = [list(map(float, l.split())) for l in open(sys.argv[1]) if l.strip()]
for i, b in enumerate(sys.argv[2:]):
    v = [r[i] for r in rows]
    ratio = statistics.median(r[i] / r[0] for r in rows)
    print("%s\n  %.2f M samples/s [%.2f-%.2f], ratio to the first %.3f" % (
        b, statistics.median(v), min(v), max(v), ratio))
PY
