#!/usr/bin/env python3
"""Writes a small generated stereo sequence for scripts/compare_outputs.sh (standard library only).

A textured background plane at 4.25 px disparity and two textured boxes in front of it (12.4 and
19.7 px) that move across the frames and overlap in the last ones; an ideal rectified rig. Writes
OUT/left/fNN.png, OUT/right/fNN.png, OUT/sbs/fNN.png (side by side), OUT/boxes_ids.txt (MOT
boxes with ids), OUT/boxes_noids.txt (ids -1, for the tracker) and OUT/rig.yml (f 500 px,
baseline 60 mm).
"""
import math, os, struct, sys, zlib

W, H, FRAMES = 320, 240, 6


def lattice(seed, cell):
    def value(ix, iy):
        h = (ix * 374761393 + iy * 668265263 + seed * 2147483647) & 0xFFFFFFFF
        h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
        return (h ^ (h >> 16)) & 0xFF

    def at(x, y):
        fx, fy = x / cell, y / cell
        ix, iy = math.floor(fx), math.floor(fy)
        tx, ty = fx - ix, fy - iy
        tx, ty = tx * tx * (3 - 2 * tx), ty * ty * (3 - 2 * ty)
        a = value(ix, iy) * (1 - tx) + value(ix + 1, iy) * tx
        b = value(ix, iy + 1) * (1 - tx) + value(ix + 1, iy + 1) * tx
        return a * (1 - ty) + b * ty

    return at


def texture(seed):
    coarse, fine = lattice(seed, 9), lattice(seed + 1, 3)
    return lambda x, y: 30 + 0.55 * coarse(x, y) + 0.25 * fine(x, y)


BG = texture(11)
# id, width, height, disparity, start x, y, x step per frame, texture
OBJECTS = [(7, 70, 60, 12.4, 40, 60, 14, texture(23)), (8, 60, 80, 19.7, 220, 110, -12, texture(37))]


def box_at(obj, frame):
    _, w, h, d, x0, y0, step, _ = obj
    return x0 + step * frame, y0, w, h


def pixel(x, y, frame, right):
    for obj in sorted(OBJECTS, key=lambda o: -o[3]):  # nearest first
        bx, by, w, h = box_at(obj, frame)
        u = x + (obj[3] if right else 0)  # the left image's column seen at right column x
        if bx <= u < bx + w and by <= y < by + h:
            v = obj[7](u - bx, y - by)
            return (int(v), int(v * 0.9), int(min(255, v * 1.1)))
    v = BG(x + (4.25 if right else 0), y)
    return (int(v * 0.95), int(v), int(v))


def write_png(path, rows):
    raw = b"".join(b"\0" + bytes(c for p in row for c in p) for row in rows)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    ihdr = struct.pack(">IIBBBBB", len(rows[0]), len(rows), 8, 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def main(out):
    for sub in ("left", "right", "sbs"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    ids, noids = [], []
    for f in range(FRAMES):
        left = [[pixel(x, y, f, False) for x in range(W)] for y in range(H)]
        right = [[pixel(x, y, f, True) for x in range(W)] for y in range(H)]
        name = "f%02d.png" % (f + 1)
        write_png(os.path.join(out, "left", name), left)
        write_png(os.path.join(out, "right", name), right)
        write_png(os.path.join(out, "sbs", name), [l + r for l, r in zip(left, right)])
        for obj in OBJECTS:
            bx, by, w, h = box_at(obj, f)
            ids.append("%d,%d,%d,%d,%d,%d,0.9,-1,-1,-1" % (f + 1, obj[0], bx, by, w, h))
            noids.append("%d,-1,%d,%d,%d,%d,0.8,-1,-1,-1" % (f + 1, bx + 1, by - 1, w, h))
    open(os.path.join(out, "boxes_ids.txt"), "w").write("\n".join(ids) + "\n")
    open(os.path.join(out, "boxes_noids.txt"), "w").write("\n".join(noids) + "\n")
    mat = lambda name, r, c, data: "%s: !!opencv-matrix\n   rows: %d\n   cols: %d\n   dt: d\n   data: [ %s ]\n" % (
        name, r, c, ", ".join("%r" % float(v) for v in data))
    k = [500, 0, 160, 0, 500, 120, 0, 0, 1]
    with open(os.path.join(out, "rig.yml"), "w") as f:
        f.write("%%YAML:1.0\n---\nimage_width: %d\nimage_height: %d\n" % (W, H))
        f.write(mat("M1", 3, 3, k) + mat("D1", 1, 5, [0] * 5) + mat("M2", 3, 3, k) + mat("D2", 1, 5, [0] * 5))
        f.write(mat("R", 3, 3, [1, 0, 0, 0, 1, 0, 0, 0, 1]) + mat("T", 3, 1, [-60, 0, 0]))


if __name__ == "__main__":
    main(sys.argv[1])
