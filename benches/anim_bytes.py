#!/usr/bin/env python3
"""Animation bytes of glTF files: the bytes of every accessor an animation sampler uses
(input and output), each accessor counted once, as count x element size (no padding).

An independent counter for the --reduce benchmarks (benches/reduce.sh): it reads the JSON
of a .gltf or the JSON chunk of a .glb and nothing else.

    benches/anim_bytes.py FILE...        # one line per file: bytes, then the path
"""
import json
import struct
import sys

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
SIZES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}


def document(path):
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] == b"glTF":
        length, kind = struct.unpack_from("<II", data, 12)
        if kind != 0x4E4F534A:
            raise SystemExit(f"{path}: the first GLB chunk is not JSON")
        return json.loads(data[20:20 + length])
    return json.loads(data)


def animation_bytes(doc):
    used = set()
    for anim in doc.get("animations", []):
        for s in anim.get("samplers", []):
            used.add(s["input"])
            used.add(s["output"])
    total = 0
    accessors = doc.get("accessors", [])
    for i in sorted(used):
        a = accessors[i]
        total += a["count"] * COMPONENTS[a["type"]] * SIZES[a["componentType"]]
    return total


def main(paths):
    for p in paths:
        print(animation_bytes(document(p)), p)


if __name__ == "__main__":
    main(sys.argv[1:])
