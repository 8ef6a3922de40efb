#!/usr/bin/python3
"""A LAMMPS data file for a pour: a disordered base of touching-free spheres on the floor (random
sequential adsorption, type 2) and the mobile spheres on a loose cubic lattice high above (type 1).

    /usr/bin/python3 bench/lammps/make_pour.py OUT.data [--n 2200] [--lx 6] [--ly 6] [--base 25] [--seed 1]
                                               [--diameters 1.0,1.2]

--diameters D1,D2,...: the mobile spheres in equal shares of these diameters (σ = 1 is the base
spheres' diameter), assigned to the lattice sites in a random order; the lattice spacing grows
with the largest. The density stays 6/π, so a sphere of diameter d has mass d³. Without it every
sphere has diameter 1 and the file is the one this script always wrote.
"""
import argparse
import math
import random


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--n", type=int, default=2200)
    p.add_argument("--lx", type=float, default=6.0)
    p.add_argument("--ly", type=float, default=6.0)
    p.add_argument("--base", type=int, default=25, help="base spheres placed by RSA on the floor")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--diameters", help="comma-separated mobile diameters, in equal shares (default: all 1)")
    a = p.parse_args()
    sizes = [float(d) for d in a.diameters.split(",")] if a.diameters else [1.0]
    if not sizes or min(sizes) <= 0:
        raise SystemExit("make_pour.py: --diameters must be positive numbers")
    rng = random.Random(a.seed)
    base = []
    for _ in range(200000):
        if len(base) == a.base:
            break
        x, y = rng.uniform(0, a.lx), rng.uniform(0, a.ly)
        ok = True
        for bx, by in base:
            dx = (x - bx + a.lx / 2) % a.lx - a.lx / 2
            dy = (y - by + a.ly / 2) % a.ly - a.ly / 2
            if dx * dx + dy * dy < 1.0:
                ok = False
                break
        if ok:
            base.append((x, y))
    if len(base) < a.base:
        raise SystemExit(f"make_pour.py: only {len(base)} base spheres fit")
    spacing = 1.2 * max(sizes)
    nx, ny = int(a.lx / spacing), int(a.ly / spacing)
    layers = math.ceil(a.n / (nx * ny))
    z0 = 2.5
    zhi = z0 + spacing * layers + 2
    atoms = [(2, 1.0, x, y, 0.5) for x, y in base]
    for k in range(a.n):
        layer, cell = divmod(k, nx * ny)
        i, j = divmod(cell, ny)
        # A small random offset breaks the lattice so the pour does not stack in columns.
        atoms.append((1, 1.0, (i + 0.5) * a.lx / nx + rng.uniform(-0.05, 0.05), (j + 0.5) * a.ly / ny + rng.uniform(-0.05, 0.05),
                      z0 + spacing * layer))
    if a.diameters:
        # A generator of its own, so that without --diameters the file is the one it always was.
        shares = [sizes[k % len(sizes)] for k in range(a.n)]
        random.Random(a.seed + 1).shuffle(shares)
        atoms[len(base):] = [(t, d, x, y, z) for (t, _, x, y, z), d in zip(atoms[len(base):], shares)]
    with open(a.out, "w") as f:
        f.write(f"pour: {a.n} mobile spheres over {len(base)} base spheres\n\n{len(atoms)} atoms\n2 atom types\n\n")
        f.write(f"0 {a.lx!r} xlo xhi\n0 {a.ly!r} ylo yhi\n0 {zhi!r} zlo zhi\n\nAtoms # sphere\n\n")
        for k, (t, d, x, y, z) in enumerate(atoms, 1):
            f.write(f"{k} {t} {d!r} {6 / math.pi!r} {x!r} {y!r} {z!r}\n")


if __name__ == "__main__":
    main()
