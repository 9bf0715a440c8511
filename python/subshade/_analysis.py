"""eigen() and smoothness(): Theorem 1's eigenstructure and measured smoothness."""
from __future__ import annotations

from typing import Any, Dict, Iterable, Optional, Union

import numpy as np

from . import _subshade as _c
from ._common import SCHEMES, Error, choice, half_physical_memory, warn_all, whole
from ._mesh import Mesh
from ._shade import _shade_options

_METHODS = ("auto", "full", "fourier")


def eigen(scheme: str, valences: Union[int, Iterable[int]], p: Union[float, Iterable[float]] = (0.5, 1.0, 2.0),
          *, method: str = "auto", rings: int = 0) -> Dict[str, Any]:
    """The two-ring subdivision matrix of valence-n vertices and Theorem 1 (`subshade analyze eigen`).

    scheme    "catmark" or "loop".  valences: one or several valences 3 .. 1000.
    p         blend exponents for Theorem 1's ratio mu^(p+1) / lambda^2 (C1 when < 1).
    method    "auto", "full" (LAPACK on the whole matrix) or "fourier" (one block per mode).
    rings     rings of the star mesh the matrix is assembled from (0: 4).

    Returns a dict of arrays over the k valences (and the m values of p):
      valence (k,) int, p (m,), lambda, mu (k,) float64, lambda_multiplicity,
      mu_multiplicity, lambda_mode, mu_mode (k,) int, p_crit (k,) (the ratio is < 1 exactly
      for p > p_crit), ratio (k, m), holds (k, m) bool, and spectra: a list of k dicts with
      values (complex128, by modulus), modes, rings, matrix ((s, s) or None for Fourier)
      and left_dominant (the limit position mask, or None).
    The matrices come from the library's own refinement stencils, never from closed forms.
    """
    s = choice("scheme", scheme, SCHEMES)
    vals = [whole("valence", v, 3, 1000) for v in np.atleast_1d(np.asarray(valences)).tolist()]
    pa = np.ascontiguousarray(np.atleast_1d(np.asarray(p, dtype=np.float64)))
    if not (np.isfinite(pa).all() and (pa > 0).all()):
        raise Error("p: every value must be positive and finite")
    rs = [_c.eigen(s, v, pa, method=choice("method", method, _METHODS), rings=whole("rings", rings, 0, 16))
          for v in vals]
    out: Dict[str, Any] = {"valence": np.array(vals, dtype=np.int64), "p": pa}
    for key, dt in (("lambda", np.float64), ("mu", np.float64), ("p_crit", np.float64),
                    ("lambda_multiplicity", np.int64), ("mu_multiplicity", np.int64),
                    ("lambda_mode", np.int64), ("mu_mode", np.int64)):
        out[key] = np.array([r[key] for r in rs], dtype=dt)
    out["ratio"] = np.stack([r["ratio"] for r in rs]) if rs else np.zeros((0, len(pa)))
    out["holds"] = out["ratio"] < 1.0
    out["spectra"] = [{k: r[k] for k in ("values", "modes", "rings", "matrix", "left_dominant", "method", "size")}
                      for r in rs]
    return out


def smoothness(mesh: Mesh, *, from_level: int = 3, to_level: Optional[int] = None, tol: float = 0.05,
               max_faces: Optional[int] = None, normals_level: int = 0, weights_level: Union[int, str] = "auto",
               average: str = "linear", p: Any = 1.0, scheme: str = "auto", boundary: str = "corner",
               threads: int = 0) -> Dict[str, Any]:
    """Measured smoothness of every normal field near each extraordinary point
    (`subshade analyze smoothness`).

    The mesh is shaded at every level from_level .. to_level (default 7; without an explicit
    to_level it stops at the deepest level with at most 4M faces, as the command, and any
    to_level is lowered to what half the physical memory holds, with a warning).  For each
    field and level the discrete normal derivative D_l (radians per unit length over the
    one-ring) and its growth factor D_l / D_(l-1); a field is flagged not C1 when the last
    factor exceeds 1 + tol.  Shading options as for shade() (weights_level defaults to
    "auto" so that A3 can be measured).

    Returns {"from", "to", "tol", "scheme", "fields": {name: computed}, "points": [...],
    "warnings"}; each point is a dict: vertex, valence, boundary, lambda, mu, expected
    (mu / lambda^2), deriv and growth ((6, levels) arrays, rows n_L, n_S, A1..A4), not_c1,
    rising, falling, other_eigenvalue ((6,) bool), implied, nearest ((6,) float64).
    """
    o = _shade_options(mesh, scheme=scheme, boundary=boundary, normals_level=normals_level,
                       weights_level=weights_level, average=average, p=p, threads=threads)
    fl = whole("from_level", from_level, 1, _c.MAX_LEVEL - 1)
    tl = 0 if to_level is None else whole("to_level", to_level, fl + 1, _c.MAX_LEVEL)
    mf = (4 << 20 if to_level is None else 0) if max_faces is None else whole("max_faces", max_faces, 1, 2 ** 63)
    if not (tol > 0 and np.isfinite(tol)):
        raise Error(f"tol must be positive (got {tol!r})")
    if o["normals_level"] > fl or o["weights_level"] > fl:
        raise Error("normals_level and weights_level must not be above from_level (the first level measured)")
    d = _c.smoothness(mesh.vertices, mesh.face_offsets, mesh.face_indices, fl, tl, float(tol), mf,
                      half_physical_memory(), **o)
    warn_all(d["warnings"])
    d["fields"] = {name: bool(have) for name, have in d["fields"]}
    d["scheme"] = SCHEMES[d["scheme"]]
    return d
