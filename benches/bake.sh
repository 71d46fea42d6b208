#!/usr/bin/env bash
# Owns: the bake timing harness (see benches/README.md).
#
# Builds release, generates (and caches under target/bench-assets/) the reference asset
# with examples/gen_asset, then times `gltf-resample bake IN -o OUT --fps 30 -q -j N` for
# each format {.gltf+.bin, .glb} x jobs {1, 2}: RUNS runs under /usr/bin/time -v after one
# untimed warm-up, reporting the median wall time (ns clock around the run), median peak
# RSS (time -v), the median bake phase (from --timings, when the CLI has it) and a "copy
# floor" (cp the input + write as many bytes as the output has). Prints a markdown table.
#
#   benches/bake.sh             the table above
#   benches/bake.sh --scaling   K, 2K and 4K keys (-j SCALING_JOBS): time and RSS ratios
#
# Environment: JOINTS (500) KEYS (4800) SEED (1) INPUTS (channel|joint, default channel)
#   RUNS (5) FORMATS ("gltf glb") JOBS_LIST ("1 2") SCALING_JOBS (1)
#   BAKE_CMD (default: target/release/gltf-resample, built here) -- a stand-in for testing
#   the harness; it is called as `$BAKE_CMD bake IN -o OUT --fps 30 -q -j N [--timings]`.
#
# Exit status: 0 with a table; 1 if a bake fails (its stderr is shown, no numbers are
# printed); 2 on a setup problem (missing /usr/bin/time, build failure, bad arguments).

set -euo pipefail

die() {
	echo "bake.sh: $*" >&2
	exit 2
}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"

MODE=table
case "${1:-}" in
"") ;;
--scaling) MODE=scaling ;;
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
RUNS=${RUNS:-5}
FORMATS=${FORMATS:-gltf glb}
JOBS_LIST=${JOBS_LIST:-1 2}
SCALING_JOBS=${SCALING_JOBS:-1}
TIME=/usr/bin/time

[[ $RUNS =~ ^[1-9][0-9]*$ ]] || die "RUNS must be a positive integer, not '$RUNS'"
for v in JOINTS KEYS SEED; do
	[[ ${!v} =~ ^[0-9]+$ ]] || die "$v must be a non-negative integer, not '${!v}'"
done

if ! "$TIME" -v true >/dev/null 2>&1; then
	die "GNU time not found at $TIME (Debian/Ubuntu: apt-get install time)"
fi

# --- build -----------------------------------------------------------------------------
if [[ -n ${BAKE_CMD:-} ]]; then
	echo "bake.sh: timing BAKE_CMD=$BAKE_CMD (not built here)" >&2
	cargo build --release --quiet --example gen_asset || die "cargo build failed"
	BAKE_NOTE=" bake: BAKE_CMD=$BAKE_CMD"
else
	BAKE_NOTE=""
	cargo build --release --quiet --bin gltf-resample --example gen_asset ||
		die "cargo build failed"
	BAKE_CMD=$ROOT/target/release/gltf-resample
fi
GEN=$ROOT/target/release/examples/gen_asset
read -r -a BAKE <<<"$BAKE_CMD"

TIMINGS_FLAG=()
if "${BAKE[@]}" bake --help 2>/dev/null | grep -q -- '--timings'; then
	TIMINGS_FLAG=(--timings)
fi

ASSETS=$ROOT/target/bench-assets
WORK=$ROOT/target/bench-out
mkdir -p "$ASSETS" "$WORK"

# --- helpers ---------------------------------------------------------------------------

# median [PRINTF_FORMAT] < numbers (one a line) -> the median (mean of the middle two for
# an even count), printed with PRINTF_FORMAT (default %.3f)
median() {
	sort -g | awk -v fmt="${1:-%.3f}\n" '{ v[NR] = $1 } END {
		if (NR == 0) { print "nan"; exit }
		if (NR % 2) printf fmt, v[(NR + 1) / 2]
		else printf fmt, (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

# ratio A B -> A / B with 2 decimals ("n/a" when either is missing)
ratio() {
	awk -v a="$1" -v b="$2" 'BEGIN {
		if (a == "" || b == "" || a == "n/a" || b == "n/a" || b + 0 == 0) print "n/a"
		else printf "%.2f\n", a / b }'
}

now_ns() { date +%s%N; }

# secs T0_NS T1_NS -> elapsed seconds, 3 decimals
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3f\n", (b - a) / 1e9 }'; }

# asset K FORMAT -> path of the cached asset (generated when missing or older than GEN)
asset() {
	local keys=$1 fmt=$2
	local stem="j${JOINTS}-k${keys}-s${SEED}-${INPUTS}"
	local out="$ASSETS/$stem.$fmt"
	if [[ ! -e $out || $GEN -nt $out || ($fmt == gltf && ! -e $ASSETS/$stem.bin) ]]; then
		echo "bake.sh: generating $out" >&2
		# Into a scratch folder first, so an interrupted run leaves no half-written asset
		# that looks cached; the .bin (named after the stem) moves before its .gltf.
		local tmp="$ASSETS/.gen.$$"
		rm -rf "$tmp" && mkdir -p "$tmp"
		"$GEN" --joints "$JOINTS" --keys "$keys" --seed "$SEED" --inputs "$INPUTS" \
			-o "$tmp/$stem.$fmt" >&2 || die "gen_asset failed"
		if [[ $fmt == gltf ]]; then mv -f "$tmp/$stem.bin" "$ASSETS/"; fi
		mv -f "$tmp/$stem.$fmt" "$out"
		rmdir "$tmp"
	fi
	echo "$out"
}

# files_of PATH -> the file and, for a .gltf, its .bin
files_of() {
	local p=$1
	echo "$p"
	if [[ $p == *.gltf && -e ${p%.gltf}.bin ]]; then echo "${p%.gltf}.bin"; fi
}

# bytes_of PATH -> total size of files_of PATH
bytes_of() {
	local total=0 f
	while read -r f; do total=$((total + $(stat -c %s "$f"))); done < <(files_of "$1")
	echo "$total"
}

# bench IN FMT JOBS -> sets R_WALL (s), R_RSS (MB), R_BAKE (ms or n/a; R_BAKE_RAW unrounded),
# R_OUTBYTES
bench() {
	local in=$1 fmt=$2 jobs=$3
	local out="$WORK/out.$fmt" log="$WORK/time.log" err="$WORK/stderr.log"
	local walls=() rsss=() bakes=() i rc t0 t1
	for ((i = 0; i <= RUNS; i++)); do # run 0 is the untimed warm-up
		rm -f "$out" "${out%.*}.bin"
		rc=0 t0=$(now_ns)
		"$TIME" -v -o "$log" "${BAKE[@]}" bake "$in" -o "$out" --fps 30 -q -j "$jobs" \
			"${TIMINGS_FLAG[@]}" 2>"$err" >/dev/null || rc=$?
		t1=$(now_ns)
		if ((rc != 0)) || [[ ! -s $out ]]; then
			echo >&2
			echo "bake.sh: BAKE FAILED (exit $rc): ${BAKE[*]} bake $in -o $out -j $jobs" >&2
			((rc != 0)) || echo "bake.sh: exit 0 but no output file $out" >&2
			sed 's/^/  | /' "$err" | tail -n 20 >&2
			echo "bake.sh: no numbers reported." >&2
			exit 1
		fi
		((i == 0)) && continue
		# Wall time from the ns clock around the run: /usr/bin/time's "Elapsed" has only
		# 10 ms resolution. Peak RSS is time's "Maximum resident set size".
		walls+=("$(secs "$t0" "$t1")")
		rsss+=("$(awk -F': ' '/Maximum resident set size/ { printf "%.1f\n", $2 / 1024 }' "$log")")
		if ((${#TIMINGS_FLAG[@]})); then
			local b
			b=$(sed -n 's/.*[:,] bake \([0-9.]*\) ms.*/\1/p' "$err" | head -n 1)
			[[ -n $b ]] && bakes+=("$b")
		fi
	done
	R_WALL=$(printf '%s\n' "${walls[@]}" | median)
	R_RSS=$(printf '%s\n' "${rsss[@]}" | median %.1f)
	if ((${#bakes[@]} == RUNS)); then
		R_BAKE_RAW=$(printf '%s\n' "${bakes[@]}" | median %.6g)
		R_BAKE=$(printf '%.1f' "$R_BAKE_RAW")
	else
		R_BAKE=n/a R_BAKE_RAW=n/a
	fi
	R_OUTBYTES=$(bytes_of "$out")
}

# copy_floor IN OUTBYTES -> median seconds of `cp IN (+ .bin)` + writing OUTBYTES bytes
copy_floor() {
	local in=$1 outbytes=$2 times=() i t0 t1 f
	for ((i = 0; i <= RUNS; i++)); do
		rm -rf "$WORK/copy" && mkdir -p "$WORK/copy"
		t0=$(now_ns)
		while read -r f; do cp "$f" "$WORK/copy/"; done < <(files_of "$in")
		head -c "$outbytes" /dev/zero >"$WORK/copy/out"
		t1=$(now_ns)
		((i == 0)) || times+=("$(secs "$t0" "$t1")")
	done
	rm -rf "$WORK/copy"
	printf '%s\n' "${times[@]}" | median
}

fmt1() { if [[ $1 == n/a ]]; then echo n/a; else printf '%.1f\n' "$1"; fi; }

mb() { awk -v b="$1" 'BEGIN { printf (b < 1e7 ? "%.3f\n" : "%.1f\n"), b / 1e6 }'; }

header() {
	local in fmt
	read -r fmt _ <<<"$FORMATS"
	in=$(asset "$KEYS" "$fmt")
	echo
	echo "gltf-resample bake, $(nproc) cores, RUNS=$RUNS (median), $(date -u +%Y-%m-%dT%H:%MZ)," \
		"commit $(git describe --always --dirty 2>/dev/null || echo '?')$BAKE_NOTE"
	echo "asset: gen_asset --joints $JOINTS --keys $KEYS --seed $SEED --inputs $INPUTS" \
		"($((3 * JOINTS)) channels, $((3 * JOINTS * KEYS)) keys, .$fmt $(mb "$(bytes_of "$in")") MB)"
	echo
}

# --- modes -----------------------------------------------------------------------------

table() {
	declare -A BAKE_MS
	local rows=() fmt jobs in floor
	for fmt in $FORMATS; do
		in=$(asset "$KEYS" "$fmt")
		floor=""
		for jobs in $JOBS_LIST; do
			echo "bake.sh: $fmt -j $jobs ..." >&2
			bench "$in" "$fmt" "$jobs"
			[[ -n $floor ]] || floor=$(copy_floor "$in" "$R_OUTBYTES")
			BAKE_MS[$fmt.$jobs]=$R_BAKE_RAW
			rows+=("| .$fmt | $jobs | $(mb "$(bytes_of "$in")") | $(mb "$R_OUTBYTES") | $R_WALL | $floor | $(ratio "$R_WALL" "$floor") | $R_RSS | $R_BAKE |")
		done
	done
	header # only now: nothing is printed on stdout unless every bake succeeded
	echo "| format | -j | in MB | out MB | wall s | copy floor s | wall/floor | peak RSS MB | bake phase ms |"
	echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
	printf '%s\n' "${rows[@]}"
	local first last
	read -r -a jl <<<"$JOBS_LIST"
	first=${jl[0]} last=${jl[-1]}
	if [[ $first != "$last" ]]; then
		echo
		echo "| format | bake phase -j $first ms | bake phase -j $last ms | ratio (-j $first / -j $last) |"
		echo "|---|---:|---:|---:|"
		for fmt in $FORMATS; do
			local a=${BAKE_MS[$fmt.$first]} b=${BAKE_MS[$fmt.$last]}
			echo "| .$fmt | $(fmt1 "$a") | $(fmt1 "$b") | $(ratio "$a" "$b") |"
		done
	fi
	if ((${#TIMINGS_FLAG[@]} == 0)); then
		echo
		echo "(the CLI has no --timings: bake phase not measured)"
	fi
}

scaling() {
	local fmt k in prev_wall prev_rss prev_bake rows=()
	for fmt in $FORMATS; do
		prev_wall="" prev_rss="" prev_bake=""
		for k in "$KEYS" $((2 * KEYS)) $((4 * KEYS)); do
			in=$(asset "$k" "$fmt")
			echo "bake.sh: scaling $fmt K=$k -j $SCALING_JOBS ..." >&2
			bench "$in" "$fmt" "$SCALING_JOBS"
			rows+=("| .$fmt | $k | $(mb "$(bytes_of "$in")") | $R_WALL | $(ratio "$R_WALL" "$prev_wall") | $R_BAKE | $(ratio "$R_BAKE_RAW" "$prev_bake") | $R_RSS | $(ratio "$R_RSS" "$prev_rss") |")
			prev_wall=$R_WALL prev_rss=$R_RSS prev_bake=$R_BAKE_RAW
		done
	done
	header
	echo "Scaling, -j $SCALING_JOBS: each ratio is against the row above (linear: 2.00)."
	echo
	echo "| format | keys/channel | in MB | wall s | wall ratio | bake phase ms | bake ratio | peak RSS MB | RSS ratio |"
	echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
	printf '%s\n' "${rows[@]}"
}

"$MODE"
