"""The held sheet's rim creep under one set of scene overrides, from the creep fixture (benchmarks/creep.py).

    python -m benchmarks.creep_probe FACTOR [section.key=value ...]

FACTOR times the force criterion's step (the density relaxation time held at the
force criterion's, as in benchmarks/test_creep.py). Prints the rim's (r > 0.33 m)
mean radial and vertical displacement over 0.05 to 0.15 s after the fixture, per
0.1 s (m), and the steps, Picard iterates, viscous PCG iterations and wall time.
The rows of benchmarks/journal/2026-12-25-creeping-sheet.md's "The friction wall made tangential" table.
"""
import sys
import time

import numpy as np

from benchmarks import creep
from benchmarks.test_creep import RIM, _step_overrides


def probe(factor, extra=()):
    """(dr, dz) of the rim per 0.1 s (m) and the counts of 0.15 s at ``factor`` times the force step."""
    overrides, _ = _step_overrides(factor)
    sim = creep.load(overrides + list(extra))
    wall = time.time()
    snaps, counts = creep.advance(sim, (0.05, 0.15))
    counts["wall_s"] = time.time() - wall
    rim = np.hypot(snaps[0][:, 0], snaps[0][:, 1]) > RIM
    a, b = snaps[1][rim], snaps[2][rim]
    return float((np.hypot(b[:, 0], b[:, 1]) - np.hypot(a[:, 0], a[:, 1])).mean()), float((b[:, 2] - a[:, 2]).mean()), counts


if __name__ == "__main__":
    factor, extra = float(sys.argv[1]), sys.argv[2:]
    dr, dz, c = probe(factor, extra)
    print(f"factor {factor} {' '.join(extra)}: rim dr {dr * 1e6:.2f} um, dz {dz * 1e6:.2f} um per 0.1 s; steps {c['steps']}, "
          f"Picard {c['picard']}, viscous PCG {c['viscous_pcg']}, wall {c['wall_s']:.0f} s")
