#!/usr/bin/python3
"""The Python module's analysis time against arches-analyzer analyze on the same configuration.

    PYTHONPATH=build/python bench/python/module_vs_cli.py CONFIG.pb [--repeat K] [--build build]

Both analyse the first configuration of CONFIG.pb K times (the CLI in one process, from a file of K
copies) with every descriptor. Reported: the median of the analyzer's own compute_seconds on each
side, the module's median wall time per arches.analyze() call (numpy → message → analysis → numpy,
the conversions included), and the CLI's process wall time for one configuration (reading the file
and writing the JSON included), each with its ratio to the CLI's compute_seconds.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

import arches


def varint_message(path):
    """The first length-delimited message of a .pb file, with its length prefix."""
    data = open(path, "rb").read()
    size, shift, k = 0, 0, 0
    while True:
        b = data[k]
        size |= (b & 0x7F) << shift
        k += 1
        shift += 7
        if not b & 0x80:
            return data[:k + size]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("config")
    p.add_argument("--repeat", type=int, default=10)
    p.add_argument("--build", default="build")
    a = p.parse_args()
    cli = os.path.join(a.build, "analyzer", "arches-analyzer")
    one = varint_message(a.config)
    with tempfile.TemporaryDirectory() as d:
        single, many = os.path.join(d, "one.pb"), os.path.join(d, "many.pb")
        open(single, "wb").write(one)
        open(many, "wb").write(one * a.repeat)
        out = os.path.join(d, "out.json")
        subprocess.run([cli, "analyze", "-i", many, "-o", out], check=True, capture_output=True)
        cli_compute = statistics.median(x["compute_seconds"] for x in json.load(open(out)))
        walls = []
        for _ in range(3):
            t = time.perf_counter()
            subprocess.run([cli, "analyze", "-i", single, "-o", out], check=True, capture_output=True)
            walls.append(time.perf_counter() - t)
        cli_wall = statistics.median(walls)
        n = json.load(open(out))["n_mobile"]

    config = arches.read_configurations(a.config)[0]
    arches.analyze(config)  # the first call allocates the analyzer's buffers, as the CLI's first does
    module_wall, module_compute = [], []
    for _ in range(a.repeat):
        t = time.perf_counter()
        r = arches.analyze(config)
        module_wall.append(time.perf_counter() - t)
        module_compute.append(r["compute_seconds"])
    mw, mc = statistics.median(module_wall), statistics.median(module_compute)
    print(f"N = {n}, {a.repeat} repeats, medians in ms")
    print(f"  CLI compute_seconds          {1e3 * cli_compute:9.2f}")
    print(f"  module compute_seconds       {1e3 * mc:9.2f}  ({mc / cli_compute:.3f} x CLI compute)")
    print(f"  module analyze() call        {1e3 * mw:9.2f}  ({mw / cli_compute:.3f} x CLI compute)")
    print(f"  CLI process, one config      {1e3 * cli_wall:9.2f}  ({cli_wall / cli_compute:.3f} x CLI compute)")


if __name__ == "__main__":
    main()
