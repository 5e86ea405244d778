"""Record, or check against a record, the package's outward behaviour, bit for bit.

A change that reorganises code without meaning to change what it computes runs this
before (``record``) and after (``check``): the quick benchmark's JSON report and a
sweep of two sea states must come out identical, but for the wall-clock timings and the
folders the shipped policies were read from (the checkout's location).

    python benchmarks/behaviour_identity.py record outputs/identity-before
    python benchmarks/behaviour_identity.py check outputs/identity-before [--into DIR]
    python benchmarks/behaviour_identity.py compare outputs/identity-before DIR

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
#: Keys whose values are where the checkout lies (the shipped policies' folders).
LOCATION_KEYS = ("run_dir",)

SWEEP_ARGS = ["--hs", "0.8", "1.5", "--tp", "7.85", "--duration", "120", "--workers", "1"]


def _without_timings(value: Any) -> Any:
    if isinstance(value, dict):
        return {
            k: _without_timings(v)
            for k, v in value.items()
            if not any(key in k for key in TIMING_KEYS) and k not in LOCATION_KEYS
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


def _json_differences(before: Any, after: Any, path: str = "") -> list[str]:
    """Where two JSON values differ, as ``path: before != after``."""
    if isinstance(before, dict) and isinstance(after, dict):
        out = [f"{path}/{k}: only in one file" for k in sorted(set(before) ^ set(after))]
        for key in sorted(set(before) & set(after)):
            out += _json_differences(before[key], after[key], f"{path}/{key}")
        return out
    if isinstance(before, list) and isinstance(after, list) and len(before) == len(after):
        out = []
        for i, (a, b) in enumerate(zip(before, after, strict=True)):
            out += _json_differences(a, b, f"{path}[{i}]")
        return out
    return [] if before == after else [f"{path}: {before!r} != {after!r}"]


def compare(before: Path, after: Path) -> int:
    """Compare two recorded folders; print the differences; 0 when identical."""
    differences = [
        f"benchmark.json {d}"
        for d in _json_differences(
            _without_timings(json.loads((before / "benchmark.json").read_text())),
            _without_timings(json.loads((after / "benchmark.json").read_text())),
        )
    ]
    differences += _sweep_differences(before / "sweep.nc", after / "sweep.nc")
    for line in differences[:40]:
        print("DIFFERENT:", line)
    if len(differences) > 40:
        print(f"... and {len(differences) - 40} more differences")
    if not differences:
        print("identical: the quick benchmark's JSON and the sweep of two sea states")
    return 1 if differences else 0


def check(record: Path, into: Path | None = None) -> int:
    """Produce the outputs again (into ``into``, default a temporary folder) and compare
    them with ``record``; 0 when identical."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) if into is None else into
        produce(folder)
        return compare(record, folder)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", choices=("record", "check", "compare"))
    parser.add_argument("folder", type=Path)
    parser.add_argument("after", type=Path, nargs="?", help="compare: the second folder")
    parser.add_argument(
        "--into", type=Path, default=None, help="check: keep the new outputs in this folder"
    )
    args = parser.parse_args()
    if args.mode == "record":
        produce(args.folder)
        print(f"recorded in {args.folder}")
        return 0
    if args.mode == "compare":
        if args.after is None:
            parser.error("compare needs two folders")
        return compare(args.folder, args.after)
    return check(args.folder, args.into)


if __name__ == "__main__":
    sys.exit(main())
