#!/usr/bin/env python3
"""Writes building.obj: the exterior scene of examples/fig8 (after Fig. 8 of
Nishita & Nakamae 1986): an office block with vertical fins and balcony
slabs, a lower wing, a canopy on columns, trees, garden walls, benches and
neighbouring blocks. Every part is an axis-aligned box (12 triangles), 84
boxes, 1008 triangles; the benchmark crates/skyband/benches/render.rs reads
the same file. Run: python3 make_building.py > building.obj
"""

boxes = []  # (material, (x0, y0, z0), (x1, y1, z1))


def box(m, lo, hi):
    boxes.append((m, lo, hi))


# Main block, 30 x 14 x 12 m, its south face at y = 0.
box("wall", (0, 0, 0), (30, 14, 12))
# Roof parapet.
box("wall", (0, 0, 12), (30, 0.3, 12.9))
box("wall", (0, 13.7, 12), (30, 14, 12.9))
box("wall", (0, 0.3, 12), (0.3, 13.7, 12.9))
box("wall", (29.7, 0.3, 12), (30, 13.7, 12.9))
# Vertical fins on the south face.
for i in range(16):
    x = 0.9 + i * 1.9
    box("fin", (x, -0.6, 0), (x + 0.25, 0, 12))
# Balcony slabs.
for z in (3.0, 6.0, 9.0):
    box("slab", (0, -1.2, z), (30, 0, z + 0.2))
# West wing, lower, with its own fins.
box("wall", (-14, 2, 0), (0, 12, 7))
for i in range(8):
    x = -13.2 + i * 1.7
    box("fin", (x, 1.5, 0), (x + 0.3, 2, 7))
# Canopy on six columns in front of the entrance.
for i in range(6):
    x = 2 + i * 5.2
    box("column", (x, -6.4, 0), (x + 0.4, -6, 3.5))
box("slab", (1, -7, 3.5), (29, -5, 3.8))
# Trees: trunk and crown.
for i, (x, y) in enumerate([(-20, -12), (-12, -14), (-4, -16), (36, -12), (42, -6),
                            (38, 4), (-22, -2), (14, -20), (24, -18), (6, -22)]):
    h = 4.0 + (i % 3)
    box("trunk", (x - 0.2, y - 0.2, 0), (x + 0.2, y + 0.2, h * 0.5))
    box("tree", (x - 1.6, y - 1.6, h * 0.5), (x + 1.6, y + 1.6, h))
# Garden walls.
for (lo, hi) in [((-18, -9, 0), (-6, -8.7, 1.2)), ((34, -10, 0), (34.3, 2, 1.2)),
                 ((-24, -8, 0), (-23.7, 6, 1.2)), ((8, -12, 0), (22, -11.7, 0.9)),
                 ((-6, -8.7, 0), (-5.7, -3, 1.2)), ((30, 14, 0), (40, 14.3, 2.0))]:
    box("low_wall", lo, hi)
# Benches.
for i in range(10):
    x = -2 + i * 3.4
    box("bench", (x, -10, 0), (x + 1.8, -9.5, 0.45))
# Neighbouring blocks behind.
for i, (x0, x1, h) in enumerate([(-40, -26, 18), (-24, -16, 10), (-14, 0, 14), (2, 16, 22),
                                 (18, 30, 16), (32, 44, 12), (46, 58, 20), (60, 70, 9)]):
    y0 = 24 + (i % 3) * 3
    box("neighbour", (x0, y0, 0), (x1, y0 + 10, h))


def main():
    print("# examples/fig8/building.obj, written by make_building.py:"
          f" {len(boxes)} boxes, {12 * len(boxes)} triangles")
    corners = lambda lo, hi: [(hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1],
                               hi[2] if i & 4 else lo[2]) for i in range(8)]
    faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    base = 1
    for m, lo, hi in boxes:
        print(f"usemtl {m}")
        for c in corners(lo, hi):
            print("v " + " ".join(f"{v:g}" for v in c))
        for q in faces:
            a, b, c, d = (base + k for k in q)
            print(f"f {a} {b} {c}")
            print(f"f {a} {c} {d}")
        base += 8


if __name__ == "__main__":
    main()
