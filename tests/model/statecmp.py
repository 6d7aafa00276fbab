"""Bit-for-bit comparison of two saved model states (``Model.state_dict()``)."""

import json

import numpy as np


def state_difference(a, b):
    """None when the two states are identical bit for bit (every array: key, dtype,
    shape and bytes; the metadata: equal as JSON), else a description of the first
    difference."""
    (aa, am), (ba, bm) = a, b
    if set(aa) != set(ba):
        return f"array keys differ: {sorted(set(aa) ^ set(ba))}"
    for k in sorted(aa):
        x, y = np.asarray(aa[k]), np.asarray(ba[k])
        if x.dtype != y.dtype or x.shape != y.shape or x.tobytes() != y.tobytes():
            return f"array {k} differs: {x.dtype}{x.shape} vs {y.dtype}{y.shape}"
    ja, jb = json.dumps(am, sort_keys=True), json.dumps(bm, sort_keys=True)
    if ja != jb:
        for k in sorted(set(am) | set(bm)):
            if am.get(k) != bm.get(k):
                return f"metadata {k!r} differs: {am.get(k)!r:.200} vs {bm.get(k)!r:.200}"
        return "metadata differs"
    return None
