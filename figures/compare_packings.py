#!/usr/bin/env python3
"""Compare the packings of a store: every descriptor per packing as mean ± standard error over the
seeds that made it, and the shift from the loosest to the densest packing with Welch's t and a
Kolmogorov–Smirnov test of θ (figures/paperfigs/comparison.py says how). Runs of one preset (or one
amplitude) that differ only in their seed are one packing.

    /usr/bin/python3 figures/compare_packings.py --db data/arches.db [--runs R1,R2,...] [--slab 10]
                                                 [--json out.json] [--markdown out.md]
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from paperfigs.comparison import compare, json_ready, markdown  # noqa: E402
from paperfigs.store import Store, StoreError, load_runs  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--db", required=True, help="arches store database")
    parser.add_argument("--runs", help="comma-separated run ids (default: every run)")
    parser.add_argument("--slab", type=float, default=10.0, help="height slab of the vertical profiles (σ)")
    parser.add_argument("--json", help="write the numbers here")
    parser.add_argument("--markdown", help="write the tables here (default: standard output only)")
    args = parser.parse_args()
    if not args.slab > 0:
        parser.error(f"--slab {args.slab} must be positive")
    try:
        store = Store(args.db)
        runs = load_runs(store, args.runs.split(",") if args.runs else None)
        result = compare(runs, args.slab, store)
    except (StoreError, ValueError) as e:
        print(f"compare_packings: error: {e}", file=sys.stderr)
        return 2
    text = markdown(result)
    sys.stdout.write(text)
    if args.markdown:
        Path(args.markdown).write_text(text)
    if args.json:
        Path(args.json).write_text(json.dumps(json_ready(result), indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
