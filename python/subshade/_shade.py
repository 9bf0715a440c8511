"""subdivide() and shade(): refinement, limit surface and the blended normal fields."""
from __future__ import annotations

import os
from typing import Any, Dict, Iterable, List, Optional, Union

import numpy as np

from . import _subshade as _c
from ._common import (AVERAGES, BOUNDARIES, FIELDS, NORMALS_FROM, SHARP_WEIGHTS, UV_LINEAR, Error, choice,
                      field_name, half_physical_memory, scheme_index, warn_all, whole)
from ._mesh import Mesh

_MAX_LEVEL = _c.MAX_LEVEL


def subdivide(mesh: Mesh, scheme: str = "auto", levels: int = 2, boundary: str = "corner",
              limit: bool = False, *, threads: int = 0, max_memory: Optional[int] = None) -> Mesh:
    """Refine mesh uniformly: what `subshade subdivide` writes, bit for bit.

    scheme      "auto" (Loop for an all-triangle mesh, else Catmull-Clark), "catmark" or "loop".
    levels      0 .. 12 refinement steps.
    boundary    "corner" (OpenSubdiv's VTX_BOUNDARY_EDGE_AND_CORNER: boundary vertices with one
                face stay sharp) or "edge" (VTX_BOUNDARY_EDGE_ONLY).
    limit       move the level-L vertices to the limit surface and set .normals to the limit
                normals n_L (unit, on the side the winding gives; 0,0,0 where degenerate, with
                a warning).  Catmull-Clark at level 0 needs an all-quad mesh.
    threads     0 or 1: the calling thread; more: a pool (results identical for any count).
    max_memory  refuse (subshade.Error) jobs estimated above this many bytes; default half
                the physical memory, as the command.

    Returns a new Mesh of level L (vertices (n, 3) float64, faces all quads or all
    triangles for L >= 1).  The GIL is released while the library works.
    """
    levels = whole("levels", levels, 0, _MAX_LEVEL)
    threads = whole("threads", threads, 0, 64)
    budget = half_physical_memory() if max_memory is None else whole("max_memory", max_memory, 0, 2 ** 64 - 1)
    d = _c.subdivide(mesh.vertices, mesh.face_offsets, mesh.face_indices,
                     scheme=scheme_index(scheme, mesh.face_offsets),
                     boundary=choice("boundary", boundary, BOUNDARIES), levels=levels, limit=bool(limit),
                     threads=threads, max_memory=budget, edge_sharpness=mesh.edge_sharpness,
                     vertex_sharpness=mesh.vertex_sharpness)
    warnings = []
    if d["num_degenerate"]:
        warnings.append(f"{d['num_degenerate']} vertices have a degenerate limit normal (written as 0,0,0)")
        warn_all(warnings)
    return Mesh(d["positions"], d["face_start"], d["face_verts"], normals=d["normals"], warnings=warnings)


class Shade:
    """The result of shade(): every field asked for at the vertices of level L.

    Attributes (numpy arrays; a field not asked for is None / absent from the dicts):
      positions      (n, 3) float64 limit positions of level L.
      face_offsets   (F + 1,) uint32 and face_indices (C,) uint32: the level-L faces;
      faces          (F, k) uint32 (quads or triangles; a list of arrays for mixed L = 0).
      n_L            (s, 3) float64 limit normals (field "nL").
      n_S            (s, 3) float64 subdivided normals (field "nS").
      weight         {"A1".."A4": (s,) float64 b^p} for each approach asked for.
      blended        {"A1".."A4": (s, 3) float64 n_B} for each approach asked for.
      num_sectors    s: the fields' rows.  Without edges still sharp at level L, s = n and row v
                     is vertex v.  With them a vertex's faces split into sectors (a crease's two
                     sides, a corner's wedges), each with its own normal and weight: row v < n
                     is vertex v's first sector, the rest follow.
      sector_vertex  (s,) uint32 the vertex of each sector, or None when no vertex is split.
      corner_sector  (C,) uint32 the sector of each face corner (face_indices order), or None.
      uvs            (k, 2) float64 level-L texture coordinates (the control mesh's refined by
                     OpenSubdiv's face-varying rules under uv_linear), or None without UVs.
      corner_uvs     (C,) uint32 per level-L corner: its row of uvs, or None.
      face_parent    (F,) uint32 the control face each level-L face lies in.
      weights_level  {"A1".."A4": K_w used} for each approach asked for.
      warnings       the library's warnings (also issued through Python's warnings).
      scheme, boundary, levels, normals_level, p   the options used, defaults resolved.
      num_extraordinary, num_degenerate, num_cancelled   counts from the library.
      control        the control Mesh shaded (for wire overlays and EV marks).
    The arrays are the library's own buffers, handed to numpy without copies.
    """

    def __init__(self, d: Dict[str, Any], control: Mesh) -> None:
        self.positions: np.ndarray = d["positions"]
        self.face_offsets: np.ndarray = d["face_start"]
        self.face_indices: np.ndarray = d["face_verts"]
        self.n_L: Optional[np.ndarray] = d["n_L"]
        self.n_S: Optional[np.ndarray] = d["n_S"]
        names = ("A1", "A2", "A3", "A4")
        self.weight: Dict[str, np.ndarray] = {a: w for a, w in zip(names, d["weight"]) if w is not None}
        self.blended: Dict[str, np.ndarray] = {a: b for a, b in zip(names, d["blended"]) if b is not None}
        self.weights_level: Dict[str, int] = {a: k for a, k in zip(names, d["weights_level"]) if k >= 0}
        self.warnings: List[str] = d["warnings"]
        self.scheme: str = ("catmark", "loop")[d["scheme"]]
        self.boundary: str = BOUNDARIES[d["boundary"]]
        self.levels: int = d["levels"]
        self.normals_level: int = d["normals_level"]
        self.p: float = d["p"]
        self.num_extraordinary: int = d["num_extraordinary"]
        self.num_degenerate: int = d["num_degenerate"]
        self.num_cancelled: int = d["num_cancelled"]
        self.num_sectors: int = d["num_sectors"]
        self.sector_vertex: Optional[np.ndarray] = d["sector_vertex"]
        self.corner_sector: Optional[np.ndarray] = d["corner_sector"]
        self.uvs: Optional[np.ndarray] = d["uvs"]
        self.corner_uvs: Optional[np.ndarray] = d["corner_uvs"]
        self.face_parent: np.ndarray = d["face_parent"]
        self.control = control

    @property
    def num_vertices(self) -> int:
        return int(self.positions.shape[0])

    @property
    def faces(self) -> Union[np.ndarray, List[np.ndarray]]:
        """(F, k) uint32 view of the level-L faces (a list of arrays when sizes differ)."""
        return Mesh(self.positions, self.face_offsets, self.face_indices).faces

    def normals(self, field: str = "A4") -> np.ndarray:
        """The (s, 3) normals of field "nL", "nS" or "A1".."A4", one row per sector (Error if
        not computed)."""
        f = field_name(field)
        n = self.n_L if f == "nL" else self.n_S if f == "nS" else self.blended.get(f)
        if n is None:
            raise Error(f"field {f} was not computed: pass it in shade(fields=...)")
        return n

    def weights(self, field: str = "A4") -> np.ndarray:
        """b^p of field: the approach's weight; all 0 for "nL" and all 1 for "nS"."""
        f = field_name(field)
        if f in ("nL", "nS"):
            return np.full(self.num_sectors, 1.0 if f == "nS" else 0.0)
        if f not in self.weight:
            raise Error(f"field {f} was not computed: pass it in shade(fields=...)")
        return self.weight[f]

    def mesh(self, field: Optional[str] = "A4") -> Mesh:
        """The level-L surface as a Mesh with field's normals (None: without normals) and the
        level-L uvs.  Where sharp edges split vertices, Mesh.normals holds each vertex's
        first sector only: save() writes the split normals."""
        n = None if field is None else self.normals(field)[:self.num_vertices]
        return Mesh(self.positions, self.face_offsets, self.face_indices, normals=n, uvs=self.uvs,
                    corner_uvs=self.corner_uvs)

    def save(self, path: Union[str, os.PathLike], field: str = "A4", *, all_fields: bool = False,
             ascii: bool = False, double: bool = False) -> None:
        """Write what `subshade shade` writes: limit positions with field's normals; PLY and
        glTF (.glb, .gltf) add the property `weight` (b^p of field; glTF _WEIGHT) and with
        all_fields nl_x.. ns_x.. ak_x.. ak_weight for every field computed (glTF _NL, _NS,
        _AK, _AK_WEIGHT); double writes float64 PLY values.  Split normals (one per sector,
        OBJ f v/vt/vn, PLY and glTF vertices split with vertex_index) and the uvs are written
        as the command writes them."""
        props = {"weight": self.weights(field)}
        if all_fields:
            for name, arr in (("nl", self.n_L), ("ns", self.n_S)):
                if arr is not None:
                    props.update({f"{name}_{ax}": np.ascontiguousarray(arr[:, i]) for i, ax in enumerate("xyz")})
            for a in ("A1", "A2", "A3", "A4"):
                if a in self.blended:
                    k = a.lower()
                    props.update({f"{k}_{ax}": np.ascontiguousarray(self.blended[a][:, i])
                                  for i, ax in enumerate("xyz")})
                    props[f"{k}_weight"] = self.weight[a]
        ply = not os.fspath(path).lower().endswith(".obj")  # PLY and glTF take properties
        _c.write_mesh(path, self.positions, self.face_offsets, self.face_indices, normals=self.normals(field),
                      properties=props if ply else None, ascii=ascii, double=double,
                      corner_normals=self.corner_sector, uvs=self.uvs, corner_uvs=self.corner_uvs)

    def __repr__(self) -> str:
        fields = [f for f, a in (("nL", self.n_L), ("nS", self.n_S)) if a is not None] + list(self.blended)
        return (f"<subshade.Shade {self.scheme} level {self.levels}: {self.num_vertices} vertices, "
                f"fields {', '.join(fields)}>")


def _fields_mask(fields: Union[str, Iterable[str]]) -> int:
    if isinstance(fields, str):
        fields = FIELDS if fields == "all" else (fields,)
    mask = 0
    for f in fields:
        mask |= 1 << FIELDS.index(field_name(f))
    if not mask:
        raise Error("fields: name at least one of " + ", ".join(FIELDS))
    return mask


def _shade_options(mesh: Mesh, *, scheme: str, boundary: str, normals_level: int,
                   weights_level: Union[int, str], average: str, p: Any, threads: int) -> Dict[str, Any]:
    """The option keywords _subshade.shade and .smoothness take, checked and resolved."""
    o: Dict[str, Any] = {
        "scheme": scheme_index(scheme, mesh.face_offsets),
        "boundary": choice("boundary", boundary, BOUNDARIES),
        "normals_level": whole("normals_level", normals_level, 0, _MAX_LEVEL),
        "weights_level": _c.SHADE_LEVEL_AUTO if weights_level == "auto"
        else whole("weights_level (a level or 'auto')", weights_level, 0, _MAX_LEVEL),
        "average": choice("average", average, AVERAGES),
        "threads": whole("threads", threads, 0, 64),
    }
    if np.ndim(p) == 0:
        o["p"] = float(p)
        if not (o["p"] > 0 and np.isfinite(o["p"])):  # the library's own check, said as the command says it
            raise Error(f"p must be a positive finite number (got {p!r})")
    else:
        pv = np.ascontiguousarray(p, dtype=np.float64)
        if pv.shape != (mesh.num_vertices,):
            raise Error(f"p: expected a number or one value per control vertex ({mesh.num_vertices}), "
                        f"got shape {pv.shape}")
        o["p"], o["p_vertex"] = 1.0, pv
    return o


def _check_memory(mesh: Mesh, o: Dict[str, Any], levels: int, max_memory: Optional[int]) -> None:
    """The commands' estimate: the refiner's plus 28 doubles per level-L vertex (40 for
    every field); refuse above the budget."""
    budget = half_physical_memory() if max_memory is None else whole("max_memory", max_memory, 0, 2 ** 64 - 1)
    if not budget:
        return
    corners, nf = float(mesh.face_offsets[-1]), float(mesh.num_faces)
    final_v = nf * 4.0 ** levels / 2 if o["scheme"] == 1 else mesh.num_vertices if levels == 0 \
        else corners * 4.0 ** (levels - 1)
    per_vertex = 40 if o["fields"] == 0x3F else 28
    need = _c.estimate(mesh.vertices, mesh.face_offsets, mesh.face_indices, o["scheme"], o["boundary"], levels) \
        + final_v * 8.0 * per_vertex
    if need > budget:
        raise Error(f"shading {mesh.num_faces} faces at {levels} levels would need about {need / 1048576:.1f} MiB, "
                    f"above the memory budget of {budget / 1048576:.1f} MiB: use fewer levels "
                    f"(or raise max_memory)")


def shade(mesh: Mesh, fields: Union[str, Iterable[str]] = ("nL", "nS", "A4"), levels: int = 3,
          normals_level: int = 0, weights_level: Union[int, str] = 0, average: str = "linear",
          p: Union[float, np.ndarray] = 1.0, *, scheme: str = "auto", boundary: str = "corner",
          threads: int = 0, max_memory: Optional[int] = None, sharp_weights: str = "theory",
          uv_linear: str = "all", normals_from: str = "area") -> Shade:
    """Smooth blended subdivision shading (the library's ss_shade; `subshade shade`).

    mesh           the control Mesh (subshade.read, Mesh.from_arrays, Mesh.default).
    fields         names from "nL" (limit normals n_L), "nS" (subdivided normals n_S) and
                   "A1".."A4" (the blend weight b^p and the blended normal
                   n_B = normalise((1 - b^p) n_L + b^p n_S) of that approach), or "all".
    levels         the final level L, 0 .. 12 (0 shades the control mesh).
    normals_level  K_n: the level whose area-weighted normals start n_S, 0 .. L.
    weights_level  K_w: the level where blend weights start, 0 .. L, or "auto": the lowest
                   level that works for each approach (A3 needs each face at K_w to hold at
                   most one extraordinary vertex; it is the level that separates them).
    average        "linear" (affine combination, then normalise: the paper's) or "spherical"
                   (weighted spherical mean).
    p              the blend exponent p > 0: one number, or an array of one p per control
                   vertex, carried to level L by the scheme's masks.
    scheme         "auto" (Loop for all-triangle meshes), "catmark" or "loop".
    boundary       "corner" or "edge" (see subdivide).
    threads        0 or 1: the calling thread; more: the library's pool (identical results).
    max_memory     refuse (subshade.Error), before any work, a job estimated above this many
                   bytes; default half the physical memory, as the commands.
    sharp_weights  which sharp vertices count as extraordinary for the blend weights:
                   "theory" (Theorem 1 per sector, the default), or ssss's "regular",
                   "boundary", "zero" (`--sharp-weights`).
    uv_linear      how mesh.uvs are refined (OpenSubdiv's FVarLinearInterpolation): "all"
                   (default), "none", "corners-only", "corners-plus1", "corners-plus2",
                   "boundaries" (`--uv-linear`).
    normals_from   "area" (n_S starts from area-weighted normals) or "input" (from
                   mesh.input_normals, the file's vn / nx ny nz; needs normals_level 0).
    The mesh's sharpness (edge_sharpness, vertex_sharpness) applies as in the command: edges
    still sharp at level L split the fields into sectors (Shade.num_sectors).

    The approaches (the paper's; include/subshade/shade.h has every choice): blend weights
    start at K_w on its extraordinary vertices (EVs).  A1: 1 at EVs, refined linearly, no
    limit mask (b = 1 at each EP, only C0).  A2: 1 at EVs, refined by the scheme's masks,
    limit mask at L (b < 1 at the EP).  A3: 1/w_n at each EV (w_n its own limit-mask weight)
    so b = 1 with zero gradient at the EP; needs separated EVs.  A4: 1 at EVs and every
    vertex of their faces, so n_B = n_S on a neighbourhood of each EP (the recommendation).
    Outside the support b^p is exactly 0 and n_B is n_L bit for bit.

    Returns a Shade: .positions (n, 3), .faces, .n_L, .n_S, .weight["A4"] (n,),
    .blended["A4"] (n, 3), .weights_level, .warnings; all float64, C-contiguous, the
    library's buffers without copies.  The results equal `subshade shade` bit for bit.
    Raises subshade.Error with the library's message (levels out of range, K_n or K_w above
    L, p <= 0, A3 without separated extraordinary vertices naming the face and the level
    that separates them, a mesh that does not suit the scheme).  The library's warnings go
    through Python's warnings module.  The GIL is released while it runs.
    """
    levels = whole("levels", levels, 0, _MAX_LEVEL)
    o = _shade_options(mesh, scheme=scheme, boundary=boundary, normals_level=normals_level,
                       weights_level=weights_level, average=average, p=p, threads=threads)
    if o["normals_level"] > levels:
        raise Error(f"normals_level {o['normals_level']} is above levels {levels}")
    if o["weights_level"] > levels:
        raise Error(f"weights_level {o['weights_level']} is above levels {levels}")
    o["levels"] = _c.SHADE_NO_REFINEMENT if levels == 0 else levels
    o["fields"] = _fields_mask(fields)
    o["sharp_weights"] = choice("sharp_weights", sharp_weights, SHARP_WEIGHTS)
    o["uv_linear"] = choice("uv_linear", uv_linear, UV_LINEAR)
    o["normals_from"] = choice("normals_from", normals_from, NORMALS_FROM)
    _check_memory(mesh, o, levels, max_memory)
    d = _c.shade(mesh.vertices, mesh.face_offsets, mesh.face_indices, **o, **mesh._arrays())
    warn_all(d["warnings"])
    return Shade(d, mesh)
