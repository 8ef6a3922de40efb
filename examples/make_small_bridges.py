#!/usr/bin/env python3
"""Writes small_bridges.json: a hand-made, overlap-free configuration (arches.v1 JSON mapping)
with bridges whose descriptors are known on paper. Every listed support touches its sphere."""
import itertools
import json
import math

BOX = 8.0
H = 0.5 + math.sqrt(0.55)  # height of a sphere resting on a partner and two base spheres
mobile, base, supports = [], [], []  # supports: ('m', i) / ('b', j) / ('floor',)


def add_base(x, y, z=0.5):
    base.append((x % BOX, y % BOX, z))
    return ('b', len(base) - 1)


def add_mobile(x, y, z, sup=None):
    mobile.append((x % BOX, y % BOX, z))
    supports.append(sup)
    return ('m', len(mobile) - 1)


def one_on_three(cx, cy, side):
    r = side / math.sqrt(3)
    ids = [add_base(cx + r * math.cos(math.pi / 2 + 2 * math.pi * k / 3),
                    cy + r * math.sin(math.pi / 2 + 2 * math.pi * k / 3)) for k in range(3)]
    add_mobile(cx, cy, 0.5 + math.sqrt(1 - side * side / 3), ids)


def chain(x0, y0, k):
    """k spheres 1σ apart along x; ends on two base spheres, middles on one (alternating)."""
    off = math.sqrt(0.45)
    ends = [[add_base(x0 - 0.3, y0 - 0.6), add_base(x0 - 0.3, y0 + 0.6)],
            [add_base(x0 + k - 1 + 0.3, y0 - 0.6), add_base(x0 + k - 1 + 0.3, y0 + 0.6)]]
    first = len(mobile)
    ids = [add_mobile(x0 + i, y0, H) for i in range(k)]
    for i in range(k):
        sup = [ids[j] for j in (i - 1, i + 1) if 0 <= j < k]
        if i == 0:
            sup += ends[0]
        elif i == k - 1:
            sup += ends[1]
        else:
            sup.append(add_base(x0 + i, y0 + (off if i % 2 else -off)))
        supports[first + i] = sup


one_on_three(1.5, 1.5, math.sqrt(2))   # tetrahedron volume exactly 1/6
one_on_three(4.5, 1.5, 1.3)
chain(7.6, 4.0, 2)                      # two-particle bridge straddling x = 0 / 8
chain(2.5, 6.5, 4)                      # string-like bridge of 4 on 6 base spheres
add_mobile(6.6, 1.2, 0.5, [('floor',)] * 3)

n = len(mobile)
ident = lambda s: -1 if s[0] == 'floor' else (s[1] if s[0] == 'm' else n + s[1])
pos = lambda i: mobile[i] if i < n else base[i - n]


def dist(p, q):
    d = [p[k] - q[k] for k in range(3)]
    for k in range(2):
        d[k] -= BOX * round(d[k] / BOX)
    return math.sqrt(sum(v * v for v in d))


contacts = []
for i, j in itertools.combinations(range(n + len(base)), 2):
    d = dist(pos(i), pos(j))
    assert d > 1 - 1e-9, f"overlap between {i} and {j}: {d}"
    if d < 1 + 1e-9:
        contacts += [i, j]
for i in range(n):
    if pos(i)[2] < 0.5 + 1e-9:
        contacts += [i, -1]
    for s in supports[i]:
        sid = ident(s)
        assert sid == -1 or abs(dist(pos(i), pos(sid)) - 1) < 1e-9, f"support {sid} of {i} does not touch"

config = {
    "schemaVersion": 1,
    "runId": "example-small-bridges",
    "box": {"lx": BOX, "ly": BOX, "periodicX": True, "periodicY": True},
    "diameter": 1.0,
    "positions": [round(v, 15) for p in mobile for v in p],
    "basePositions": [round(v, 15) for p in base for v in p],
    "supports": [ident(s) for sup in supports for s in sup],
    "contacts": contacts,
    "generation": {"kind": "GENERATION_KIND_SEQUENTIAL", "generatorVersion": "examples/make_small_bridges.py",
                   "parameters": {"note": "hand-made: one-particle bridges, a periodic pair, a 4-chain, a floor sphere"}},
}
with open(__file__.replace("make_small_bridges.py", "small_bridges.json"), "w") as f:
    json.dump(config, f, indent=1)
    f.write("\n")
print(f"{n} mobile, {len(base)} base spheres, {len(contacts) // 2} contacts")
