"""Record, or check against a record, the package's outward behaviour, bit for bit.

A change that reorganises code without meaning to change what it computes runs this
before (``record``) and after (``check``): the quick benchmark's JSON report and a
sweep of two sea states must come out identical, but for the wall-clock timings.

    python benchmarks/behaviour_identity.py record outputs/identity-before
    python benchmarks/behaviour_identity.py check outputs/identity-before

Each run takes about 4 minutes on one core of the reference machine (the quick
benchmark dominates).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

#: Keys whose values are wall-clock measurements, not results.
TIMING_KEYS = ("wall_time", "decisions_per_s", "decisions_per_second")

SWEEP_ARGS = ["--hs", "0.8", "1.5", "--tp", "7.85", "--duration", "120", "--workers", "1"]


def _without_timings(value: Any) -> Any:
    if isinstance(value, dict):
        return {
            k: _without_timings(v)
            for k, v in value.items()
            if not any(key in k for key in TIMING_KEYS)
        }
    if isinstance(value, list):
        return [_without_timings(v) for v in value]
    return value


def _wec_gym(*args: str) -> None:
    command = [str(Path(sys.executable).with_name("wec-gym")), *args]
    print("$", " ".join(command), flush=True)
    subprocess.run(command, check=True)


def produce(folder: Path) -> None:
    """Run the quick benchmark and the sweep; write ``benchmark.json`` and ``sweep.nc``."""
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        _wec_gym("benchmark", "--quick", "--no-progress", "--output", tmp)
        report = json.loads((Path(tmp) / "benchmark.json").read_text())
    (folder / "benchmark.json").write_text(
        json.dumps(_without_timings(report), indent=1, sort_keys=True) + "\n"
    )
    sweep = folder / "sweep.nc"
    sweep.unlink(missing_ok=True)
    Path(f"{sweep}.jsonl").unlink(missing_ok=True)
    _wec_gym("sweep", *SWEEP_ARGS, "--output", str(sweep), "--no-progress")


def _sweep_differences(before: Path, after: Path) -> list[str]:
    with xr.open_dataset(before) as a, xr.open_dataset(after) as b:
        out = []
        for name in sorted(set(a.variables) | set(b.variables)):
            if name not in a.variables or name not in b.variables:
                out.append(f"sweep variable {name} only in one file")
            elif "wall_time" not in name and not np.array_equal(
                a[name].values, b[name].values, equal_nan=True
            ):
                out.append(f"sweep variable {name} differs")
        return out


def check(record: Path) -> int:
    """Produce the outputs again and compare them with ``record``; 0 when identical."""
    with tempfile.TemporaryDirectory() as tmp:
        produce(Path(tmp))
        differences = []
        if (Path(tmp) / "benchmark.json").read_text() != (record / "benchmark.json").read_text():
            differences.append("benchmark.json differs")
        differences += _sweep_differences(record / "sweep.nc", Path(tmp) / "sweep.nc")
    for line in differences:
        print("DIFFERENT:", line)
    if not differences:
        print("identical: the quick benchmark's JSON and the sweep of two sea states")
    return 1 if differences else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("record", "check"))
    parser.add_argument("folder", type=Path)
    args = parser.parse_args()
    if args.mode == "record":
        produce(args.folder)
        print(f"recorded in {args.folder}")
        return 0
    return check(args.folder)


if __name__ == "__main__":
    sys.exit(main())
