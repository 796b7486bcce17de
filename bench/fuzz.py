"""`gann-dev fuzz`: the long run of the fuzz tests (docs/reliability.md).

The same properties as in CI, with many more cases: the layer's call-sequence fuzz
(`cargo test -p fmi_layer --test fmu fuzz`, FMI2_FUZZ_CASES), its negative control, and the hypothesis
tests of both FMUs (tests/test_fuzz.py, hypothesis profile `long`). A fixed `seed` makes a run
repeatable; failures print the seed and the minimal failing case.
"""

from __future__ import annotations

import os
import subprocess
import sys

from .paths import ROOT


def main(cases: int, seed: int | None) -> bool:
    """Runs every fuzz suite with `cases` layer cases; True if all pass."""
    env = dict(os.environ, FMI2_FUZZ_CASES=str(cases))
    if seed is not None:
        env["FMI2_FUZZ_SEED"] = str(seed)
    cargo = ["cargo", "test", "--release", "--locked", "-p", "fmi_layer"]
    runs = [
        cargo + ["--test", "fmu", "fuzz", "--", "--nocapture"],
        cargo + ["--features", "negative-control", "--test", "negative_control", "--", "--nocapture"],
        [sys.executable, "-m", "pytest", "-q", "tests/test_fuzz.py", "--hypothesis-profile=long",
         *([f"--hypothesis-seed={seed}"] if seed is not None else [])],
    ]
    return all(subprocess.run(cmd, cwd=ROOT, env=env, check=False).returncode == 0 for cmd in runs)
