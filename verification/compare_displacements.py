#!/usr/bin/python3
"""How much heartcal's displacement field changes from one run to the next on one mesh.

  verification/compare_displacements.py d1.vtu d2.vtu ...

Each file is a heart-simulate --static ... --deformed output on the same mesh (point array
displacement_mm). Prints, for each successive pair, the RMS relative change
||u_a - u_b|| / ||u_b|| over the nodes and the largest nodal change. Used by
bench/phantom_bulk.sh to tell a locking-free solid (the change shrinks like 1/K) from a
locking one. Needs python3-numpy.
"""
import sys

import numpy as np

from heartcal_vtu import read_vtu

if len(sys.argv) < 3:
    raise SystemExit(__doc__)
fields = []
for path in sys.argv[1:]:
    X, _, (u,) = read_vtu(path, ["displacement_mm"])
    if fields and len(u) != len(fields[0][1]):
        raise SystemExit(f"{path}: {len(u)} nodes, not {len(fields[0][1])}: not the same mesh")
    fields.append((path, u))
u_last = fields[-1][1]
print(f"{fields[-1][0]}: RMS |u| {np.linalg.norm(u_last) / np.sqrt(len(u_last)):.4f} mm, "
      f"max {np.linalg.norm(u_last, axis=1).max():.4f} mm")
for (pa, ua), (pb, ub) in zip(fields, fields[1:]):
    d = np.linalg.norm(ua - ub, axis=1)
    print(f"{pa} -> {pb}: RMS relative change {np.linalg.norm(d) / np.linalg.norm(ub) * 100:.3f}%, "
          f"max {d.max():.4f} mm")
