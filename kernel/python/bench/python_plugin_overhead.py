#!/usr/bin/env python3
"""Overhead of a wear law written in Python against the C++ wear.archard, in the same process.

The Paper C workflow (workflows/validation/transition_paper_c.json) at 160 x 160 cells, without
its sweep, is run alternately with wear.archard, with the Python Archard law of tribosim.laws
(the same law), and with a Python law that does nothing (the cost of the call alone). The time
per call of the wear node comes from each run's summary.json (node_stats), the time of an
increment from its total. Usage (from a build tree):

    PYTHONPATH=build/python /usr/bin/python3 kernel/python/bench/python_plugin_overhead.py
"""
import argparse
import json
import pathlib
import statistics
import tempfile

import tribosim
from tribosim.laws import ArchardWear


class NoWear:
    """Reads the pressure and accumulates the pin's wear depth, adds nothing: the call alone."""
    schema = [tribosim.body("body", "worn body"),
              tribosim.number("coefficient", "m^2/N", "unused (the workflow's Archard coefficient)", 0.0)]

    def configure(self, params, scene):
        self.field = "wear_depth." + params["body"]

    def io(self):
        return {"reads": ["pressure"], "accumulates": [self.field]}

    def run(self, ctx):
        ctx.field("pressure")
        ctx.output(self.field)
        ctx.set_scalar("wear_volume", 0.0)
        ctx.set_scalar("max_wear_depth", 0.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    root = pathlib.Path(__file__).resolve().parents[3]
    parser.add_argument("--workflow", default=root / "workflows" / "validation" / "transition_paper_c.json")
    parser.add_argument("--grid", type=int, default=160, help="cells per side")
    parser.add_argument("--pixel", type=float, default=3e-6, help="cell size, m")
    parser.add_argument("--increments", type=int, default=30)
    parser.add_argument("--repeats", type=int, default=3, help="runs of each law, interleaved")
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()

    tribosim.register_plugin("wear.py_archard", ArchardWear)
    tribosim.register_plugin("wear.py_none", NoWear)
    document = json.loads(pathlib.Path(args.workflow).read_text())
    document.pop("sweep", None)
    document["parameters"].update(grid_points=args.grid, pixel_size=args.pixel, increments=args.increments)
    laws = ["wear.archard", "wear.py_archard", "wear.py_none"]
    samples = {law: {"call": [], "increment": []} for law in laws}
    with tempfile.TemporaryDirectory() as folder:
        for repeat in range(args.repeats):
            for law in laws:
                document["nodes"]["wear"]["plugin"] = law
                run = tribosim.run(document, out=pathlib.Path(folder) / f"{law}-{repeat}")
                stats = run.summary["node_stats"]["wear"]
                samples[law]["call"].append(stats["seconds"] / stats["runs"])
                samples[law]["increment"].append(run.summary["timings"]["total"] / run.summary["increments"])
    result = {law: {key: statistics.median(values) for key, values in s.items()} for law, s in samples.items()}
    increment = result["wear.archard"]["increment"]
    cxx_call = result["wear.archard"]["call"]
    print(f"Paper C workflow, {args.grid} x {args.grid} cells of {args.pixel:g} m, {args.increments} increments, "
          f"median of {args.repeats} runs each")
    print(f"{'law':18s} {'per call (ms)':>14s} {'overhead (ms)':>14s} {'of an increment':>16s}")
    for law in laws:
        call = result[law]["call"]
        print(f"{law:18s} {call * 1e3:14.3f} {(call - cxx_call) * 1e3:14.3f} "
              f"{(call - cxx_call) / increment * 100:15.2f} %")
    print(f"increment (wear.archard): {increment * 1e3:.1f} ms")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
