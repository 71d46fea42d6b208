#!/usr/bin/env bash
# Owns: alternating A/B timing of two or more builds of the CLI (see benches/README.md).
#
# On a machine whose speed drifts (a shared VM), two tables measured minutes apart cannot
# tell builds apart. This runs `BIN bake FILE -o OUT --fps 30 -q -j J --timings` for each
# BIN in turn, ROUNDS times (so every build sees the same drift), removing the output before
# each run, and prints per build the median [min-max] of every --timings phase and of the
# wall time (ms).
#
#   benches/ab.sh ROUNDS JOBS FILE BIN [BIN...]
#   benches/ab.sh 8 2 target/bench-assets/j500-k4800-s1-joint.glb old/gltf-resample target/release/gltf-resample
#
# Outputs go to a temporary folder, removed at the end. Exit status: 0 with the figures;
# 1 if a bake fails (its stderr is shown); 2 on bad arguments.

set -euo pipefail

die() {
	echo "ab.sh: $*" >&2
	exit 2
}

[[ $# -ge 4 ]] || die "usage: ab.sh ROUNDS JOBS FILE BIN [BIN...]"
ROUNDS=$1 JOBS=$2 FILE=$3
shift 3
[[ $ROUNDS =~ ^[1-9][0-9]*$ ]] || die "ROUNDS must be a positive integer, not '$ROUNDS'"
[[ $JOBS =~ ^[1-9][0-9]*$ ]] || die "JOBS must be a positive integer, not '$JOBS'"
[[ -f $FILE ]] || die "no such file: $FILE"
for b in "$@"; do
	[[ -x $b ]] || die "not an executable: $b"
done

ext=${FILE##*.}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for ((r = 0; r < ROUNDS; r++)); do
	i=0
	for b in "$@"; do
		rm -f "$work/out.$ext" "$work/out.bin"
		start=$(date +%s%N)
		if ! "$b" bake "$FILE" -o "$work/out.$ext" --fps 30 -q -j "$JOBS" --timings \
			2>>"$work/log-$i" ; then
			echo "ab.sh: $b failed:" >&2
			cat "$work/log-$i" >&2
			exit 1
		fi
		end=$(date +%s%N)
		echo "wall $(((end - start) / 1000000)) ms" >>"$work/log-$i"
		i=$((i + 1))
	done
done

i=0
for b in "$@"; do
	python3 - "$work/log-$i" "$b" <<'PY'
import re, statistics, sys
text = open(sys.argv[1]).read()
parts = []
for k in ["read", "decode", "bake", "encode", "write", "wall"]:
    v = [float(x) for x in re.findall(r"\b%s ([\d.]+) ms" % k, text)]
    if v:
        parts.append("%s %.0f [%.0f-%.0f]" % (k, statistics.median(v), min(v), max(v)))
print(sys.argv[2])
print("  " + "  ".join(parts))
PY
	i=$((i + 1))
done
