#!/usr/bin/env bash
# Owns: the `bake` target's seed corpus. Copies every file of fixtures/ and fixtures/bad/
# (recursively) into fuzz/corpus/bake, each twice with the option byte the target reads first:
# once with default options and once with loop ends, plain tangents, componentwise rotations,
# kept LINEAR segments and 1000 fps. Bit 7 of that byte names the input `.glb` (set for .glb
# files). Idempotent: the corpus folder is gitignored and only ever added to.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
corpus="$here/corpus/bake"
mkdir -p "$corpus"
n=0
while IFS= read -r -d '' f; do
  base="$(echo "${f#"$here"/../fixtures/}" | tr '/' '_')"
  glb=0
  [[ "$f" == *.glb ]] && glb=128
  for opt in 0 $((0x7f)); do
    byte=$(((opt | glb) & 0xff))
    { printf "\\x$(printf %02x "$byte")"; cat "$f"; } >"$corpus/seed-$byte-$base"
    n=$((n + 1))
  done
done < <(find "$here/../fixtures" -type f \( -name '*.gltf' -o -name '*.glb' \) -print0)
echo "seed.sh: $n seeds in $corpus" >&2
