"""Run coacd in a child process (``python -m omnidex_core.objects._coacd_worker IN.npz OUT.npz``).

coacd is native code that can crash (segfault) on some inputs; running it in a child keeps the caller alive and
lets it retry with other settings. IN holds ``vertices``, ``faces`` and ``params`` (JSON); OUT holds the pieces
concatenated with offsets (``vertices``, ``faces``, ``vert_offsets``, ``face_offsets``).
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np


def main(src: str, dst: str) -> None:
    import coacd

    coacd.set_log_level("error")
    with np.load(src) as z:
        vertices, faces, params = z["vertices"], z["faces"], json.loads(str(z["params"]))
    parts = coacd.run_coacd(coacd.Mesh(vertices.astype(np.float64), faces.astype(np.int32)), **params)
    vs = [np.asarray(v, np.float64) for v, _ in parts]
    fs = [np.asarray(f, np.int64) for _, f in parts]
    tmp = dst + ".tmp.npz"
    np.savez(tmp, vertices=np.concatenate(vs) if vs else np.zeros((0, 3)),
             faces=np.concatenate(fs) if fs else np.zeros((0, 3), np.int64),
             vert_offsets=np.cumsum([0] + [len(v) for v in vs]), face_offsets=np.cumsum([0] + [len(f) for f in fs]))
    os.replace(tmp, dst)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
