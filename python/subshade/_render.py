"""render(): the library's software renderer, and Image with save()."""
from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _subshade as _c
from ._common import MODES, Error, choice, field_name, whole
from ._mesh import Mesh
from ._shade import Shade, shade


class Image(np.ndarray):
    """An (h, w, 3) uint8 sRGB image (rows top to bottom), a numpy array with save()."""

    def save(self, path: Union[str, os.PathLike]) -> None:
        """Write an 8-bit RGB PNG through the library (temporary name, then renamed)."""
        _c.png_write(np.asarray(self), path)


def read_png(path: Union[str, os.PathLike]) -> Image:
    """Read any PNG as an (h, w, 3) uint8 Image (alpha dropped) through the library."""
    return _c.png_read(path).view(Image)


def _vec(name: str, v: Optional[Sequence[float]], n: int) -> Optional[Tuple[float, ...]]:
    if v is None:
        return None
    t = tuple(float(x) for x in np.asarray(v, dtype=np.float64).reshape(-1))
    if len(t) != n:
        raise Error(f"{name}: expected {n} numbers (got {len(t)})")
    return t


def render(obj: Union[Shade, Mesh], field: Optional[str] = "A4", mode: str = "isophotes",
           size: Tuple[int, int] = (800, 600), view: Optional[Tuple[float, float]] = None, *,
           against: str = "nL", wire: Optional[str] = None, zoom: float = 1.0, samples: int = 4,
           stripes: int = 16, light_dir: Optional[Sequence[float]] = None,
           stripe_dir: Optional[Sequence[float]] = None, color: Optional[Sequence[float]] = None,
           background: Optional[Sequence[float]] = None, scalar_range: Optional[Tuple[float, float]] = None,
           ortho: bool = False, fov: float = 30.0, colorbar: bool = True, colorbar_title: Optional[str] = None,
           threads: int = 0, **shade_options: Any) -> Image:
    """Draw a picture with the library's renderer (`subshade render`): -> (h, w, 3) uint8 Image.

    obj        a Shade (its fields are drawn) or a Mesh: with field set, the mesh is shaded
               first with shade(mesh, fields=..., weights_level="auto", **shade_options)
               as `subshade render` does; with field=None it is drawn as it is (its .normals,
               e.g. from subdivide(limit=True), or flat shading without them).
    field      the normal field drawn: "nL", "nS", "A1".."A4" (default A4).
    mode       "shaded" (Blinn-Phong), "isophotes" (bands of n.l), "reflection" (zebra
               lines), "weights" (b^p of field in a viridis-like map with colour bar),
               "angle" (degrees between field and `against`), "ev" (shaded, with the control
               mesh's extraordinary vertices marked by valence).
    size       (width, height) pixels.  view: (azimuth, elevation) degrees (default 30, 20).
    wire       None, "control" (the control net) or "refined" (the level-L edges).
    zoom, samples (1, 4, 9 .. 64 per pixel), stripes (bands), light_dir / stripe_dir (camera
    coordinates), color / background (sRGB 0..1), scalar_range (lo, hi) of the colour map,
    ortho, fov (degrees), colorbar, colorbar_title, threads (0: every processor) as the
    command's options.  The bytes are the command's for the same options; the GIL is released.
    """
    m = choice("mode", mode, MODES)
    f = None if field is None else field_name(field)
    g = field_name(against) if mode == "angle" else None
    if isinstance(obj, Mesh) and f is not None:
        wanted = {f} | ({g} if g else set())
        shade_options.setdefault("weights_level", "auto")
        shade_options.setdefault("threads", threads)
        obj = shade(obj, fields=sorted(wanted), **shade_options)
    elif shade_options:
        raise Error(f"shading options ({', '.join(shade_options)}) apply only when a Mesh is shaded here")
    if isinstance(obj, Shade):
        positions, offsets, indices, control = obj.positions, obj.face_offsets, obj.face_indices, obj.control
        normals = obj.normals(f) if f is not None else None
        normals2 = obj.normals(g) if g else None
        scalars = obj.weights(f) if f is not None else None
        corner_normals = obj.corner_sector  # split normals where sharp edges separate sectors
    elif isinstance(obj, Mesh):
        positions, offsets, indices, control = obj.vertices, obj.face_offsets, obj.face_indices, obj
        normals, normals2, scalars, corner_normals = obj.normals, None, None, None
        if mode == "angle":
            raise Error("mode 'angle' needs two normal fields: render a Shade or give field")
    else:
        raise Error(f"render: expected a Shade or a Mesh (got {type(obj).__name__})")
    wire_edges = wire_vertices = None
    if wire == "control":
        wire_edges = _c.topology(control.vertices, control.face_offsets, control.face_indices)["edges"]
        wire_vertices = control.vertices
    elif wire == "refined":
        wire_edges = _c.topology(positions, offsets, indices)["edges"]
    elif wire is not None:
        raise Error(f"wire must be None, 'control' or 'refined' (got {wire!r})")
    marks = labels = None
    if mode == "ev":
        t = _c.topology(control.vertices, control.face_offsets, control.face_indices)
        scheme = obj.scheme if isinstance(obj, Shade) else ("loop" if bool((control.face_sizes == 3).all())
                                                             else "catmark")
        ev = np.flatnonzero(t["extraordinary_" + scheme])
        ev = ev[ev < len(positions)]  # vertex i of the control mesh is vertex i of every level
        marks = np.ascontiguousarray(positions[ev])
        labels = [str(int(t["valence"][v])) for v in ev]
    w, h = (whole("size", s, 1, 16384) for s in size)
    opts = {
        "width": w, "height": h, "samples": whole("samples", samples, 1, 64), "mode": m,
        "threads": whole("threads", threads, 0, 64), "ortho": int(bool(ortho)),
        "stripes": whole("stripes", stripes, 1, 1000), "no_colorbar": int(not colorbar),
        "zoom": float(zoom), "fov": float(fov), "view": _vec("view", view, 2),
        "light_dir": _vec("light_dir", light_dir, 3), "stripe_dir": _vec("stripe_dir", stripe_dir, 3),
        "color": _vec("color", color, 3), "background": _vec("background", background, 3),
        "scalar_range": _vec("scalar_range", scalar_range, 2), "colorbar_title": colorbar_title,
    }
    if normals is None:
        corner_normals = None
    img = _c.render(positions, offsets, indices, normals, normals2, scalars, wire_edges, wire_vertices, marks,
                    labels, corner_normals=corner_normals, **opts)
    return img.view(Image)
