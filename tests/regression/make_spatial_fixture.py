"""Write tests/regression/spatial_main.npz from the current engine (run once, on main at 57291be,
before the one compiler / one run loop of issue 12).

    python tests/regression/make_spatial_fixture.py
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from spatial_cases import CASES  # noqa: E402

import vbi_exudyn as vx  # noqa: E402

OUT = Path(__file__).resolve().parent / "spatial_main.npz"
#: every EVERY-th recorded sample is kept (file size); the comparison is at those samples
EVERY = 4


def main():
    data = {}
    for name, build in CASES.items():
        r = vx.simulate(build())
        data[f"{name}::time"] = r.time[::EVERY]
        for ch, v in r.channels.items():
            data[f"{name}::{ch}"] = np.asarray(v, dtype=float)[::EVERY]
        for k in ("steps", "newton_iterations", "tyre_slide_events", "contact_switches"):
            data[f"{name}::meta::{k}"] = np.array(r.meta[k])
        print(name, len(r.time), "samples,", len(r.channels), "channels")
    np.savez_compressed(OUT, **data)
    print("wrote", OUT, OUT.stat().st_size // 1024, "kB")


if __name__ == "__main__":
    main()
