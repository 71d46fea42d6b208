#!/usr/bin/env bash
# The --reduce targets on the corpus: per file, the animation bytes (benches/anim_bytes.py:
# every accessor an animation sampler uses, counted once) of the source, the dense default
# .glb bake, the --reduce bakes (default tolerances, and ten times them), and gltfpack at
# 30 fps; then the totals and ratios. Markdown on stdout, progress on stderr.
#
#   benches/reduce.sh                    # ../shared/corpus without the pointer file
#   CORPUS=DIR EXCLUDE=REGEX GLTFPACK=PATH benches/reduce.sh
#   EXTRA="--quantize rotation,weights" benches/reduce.sh   # extra flags for the reduced bakes
set -euo pipefail
cd "$(dirname "$0")/.."
CORPUS=${CORPUS:-../shared/corpus}
EXCLUDE=${EXCLUDE:-animation_pointer}
GLTFPACK=${GLTFPACK:-/work/tools/node_modules/.bin/gltfpack}
EXTRA=${EXTRA:-}
TEN="translation=0.01,rotation=1,scale=0.01,weights=0.01"
OUT=target/bench-out/reduce
BIN=target/release/gltf-resample
cargo build --release --quiet >&2
rm -rf "$OUT" && mkdir -p "$OUT"
bytes() { python3 benches/anim_bytes.py "$1" | cut -d' ' -f1; }
echo "| file | source | dense 30 fps | --reduce | --reduce ×10 tol | gltfpack -af 30 |"
echo "|---|---:|---:|---:|---:|---:|"
tot=(0 0 0 0 0)
for f in "$CORPUS"/*.gltf "$CORPUS"/*.glb; do
  [ -e "$f" ] || continue
  name=$(basename "$f")
  if [[ "$name" =~ $EXCLUDE ]]; then continue; fi
  stem=${name%.*}
  echo "  $name" >&2
  "$BIN" bake "$f" -o "$OUT/$stem.dense.glb" -q
  # shellcheck disable=SC2086
  "$BIN" bake "$f" -o "$OUT/$stem.reduced.glb" -q --reduce $EXTRA 2>/dev/null
  # shellcheck disable=SC2086
  "$BIN" bake "$f" -o "$OUT/$stem.ten.glb" -q --reduce="$TEN" $EXTRA 2>/dev/null
  pack=0
  if [ -x "$GLTFPACK" ] && "$GLTFPACK" -i "$f" -o "$OUT/$stem.pack.glb" -af 30 >/dev/null 2>&1; then
    pack=$(bytes "$OUT/$stem.pack.glb")
  fi
  row=("$(bytes "$f")" "$(bytes "$OUT/$stem.dense.glb")" "$(bytes "$OUT/$stem.reduced.glb")" \
       "$(bytes "$OUT/$stem.ten.glb")" "$pack")
  for i in 0 1 2 3 4; do tot[$i]=$(( tot[i] + row[i] )); done
  echo "| $name | ${row[0]} | ${row[1]} | ${row[2]} | ${row[3]} | ${row[4]} |"
done
echo "| **total** | ${tot[0]} | ${tot[1]} | ${tot[2]} | ${tot[3]} | ${tot[4]} |"
python3 - "${tot[@]}" <<'PY'
import sys
src, dense, red, ten, pack = map(int, sys.argv[1:])
print()
print(f"--reduce / dense: {red / dense:.3f}; --reduce x10 tolerances / gltfpack: "
      f"{ten / pack if pack else float('nan'):.3f}")
PY
