#!/usr/bin/python3
"""A LAMMPS dump to the bridge size distribution p(n) = n N(n) / N over its frames.
    PYTHONPATH=build/python examples/lammps_dump_to_pn.py pour.dump [pn.png]   (atom type 2 = base)"""
import sys
import numpy as np
import matplotlib.pyplot as plt
import arches

counts, stabilised = np.zeros(1, dtype=np.int64), 0
for frame in arches.read_lammps_dump(sys.argv[1]):
    r = arches.analyze(arches.import_frame(frame, base_types={"2"}), request={"bridges"})
    counts = np.pad(counts, (0, max(0, len(r["size_counts"]) - len(counts)))) + np.pad(
        r["size_counts"], (0, max(0, len(counts) - len(r["size_counts"]))))
    stabilised += r["n_stabilised"]
n = np.arange(len(counts))
plt.loglog(n[1:], (n * counts / stabilised)[1:], "o")
plt.xlabel("bridge size n"), plt.ylabel("p(n)")
plt.savefig(sys.argv[2] if len(sys.argv) > 2 else "pn.png")
