"""Mesh: a polygon mesh as numpy arrays, read from OBJ / PLY / OFF or built from arrays."""
from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _subshade as _c
from ._common import Error, warn_all

FacesLike = Union[np.ndarray, Sequence[Sequence[int]]]


class Mesh:
    """A validated polygon mesh.

    Attributes (numpy arrays, C-contiguous):
      vertices          (n, 3) float64 positions.
      face_offsets      (F + 1,) uint32: face f has the corners
                        face_indices[face_offsets[f]:face_offsets[f + 1]], counter-clockwise
                        seen from outside.
      face_indices      (C,) uint32 0-based vertex indices.
      normals           (n, 3) float64 per-vertex normals, or None (set by
                        subdivide(limit=True): the limit normals n_L).
      edge_sharpness    (C,) float32 per face corner (the edge leaving that corner), or None:
                        OBJ "t crease" / "fs" / "as" data, applied as OpenSubdiv's rules apply
                        it (0 smooth, 10 and above infinitely sharp).
      vertex_sharpness  (n,) float32 ("t corner"), or None.
      face_lines        (F,) uint32 1-based source line of each face (0 unknown), or None.
      uvs               (k, 2) float64 texture coordinates (OBJ vt, PLY s t / u v /
                        texture_u texture_v), or None.
      corner_uvs        (C,) uint32 per face corner: its row of uvs (face-varying: a vertex on
                        a seam has several), or None.
      input_normals     (k, 3) float64 the file's normals as read (OBJ vn, PLY nx ny nz; not
                        normalised), or None; shade(normals_from="input") starts n_S from them.
      corner_normals    (C,) uint32 per face corner: its row of input_normals, or None.
      source            the file it was read from, or None.
      warnings          the library's warnings when it was read or built (also issued
                        through Python's warnings module).

    Build one with subshade.read(path), Mesh.from_arrays(V, F) or Mesh.default().
    """

    def __init__(self, vertices: np.ndarray, face_offsets: np.ndarray, face_indices: np.ndarray, *,
                 normals: Optional[np.ndarray] = None, edge_sharpness: Optional[np.ndarray] = None,
                 vertex_sharpness: Optional[np.ndarray] = None, face_lines: Optional[np.ndarray] = None,
                 source: Optional[str] = None, warnings: Optional[List[str]] = None,
                 uvs: Optional[np.ndarray] = None, corner_uvs: Optional[np.ndarray] = None,
                 input_normals: Optional[np.ndarray] = None, corner_normals: Optional[np.ndarray] = None) -> None:
        """Wrap arrays that are already valid (use from_arrays to check and convert)."""
        self.uvs = uvs
        self.corner_uvs = corner_uvs
        self.input_normals = input_normals
        self.corner_normals = corner_normals
        self.vertices = vertices
        self.face_offsets = face_offsets
        self.face_indices = face_indices
        self.normals = normals
        self.edge_sharpness = edge_sharpness
        self.vertex_sharpness = vertex_sharpness
        self.face_lines = face_lines
        self.source = source
        self.warnings = list(warnings or [])

    @classmethod
    def _from_dict(cls, d: Dict[str, Any], source: Optional[str] = None) -> "Mesh":
        warn_all(d["warnings"], stacklevel=4)
        return cls(d["positions"], d["face_start"], d["face_verts"], edge_sharpness=d["edge_sharpness"],
                   vertex_sharpness=d["vertex_sharpness"], face_lines=d["face_line"], source=source,
                   warnings=d["warnings"], uvs=d["uvs"], corner_uvs=d["corner_uvs"],
                   input_normals=d["normals"], corner_normals=d["corner_normals"])

    @classmethod
    def from_arrays(cls, vertices: Any, faces: FacesLike, *, face_offsets: Any = None,
                    edge_sharpness: Any = None, vertex_sharpness: Any = None,
                    fix_orientation: bool = False, triangulate: bool = False) -> "Mesh":
        """A mesh from numpy data, validated by the library (ss_mesh_validate).

        vertices: (n, 3) numbers.  faces, one of:
          - an (F, k) integer array (all faces with k corners),
          - a sequence of index sequences (any sizes), e.g. [[0, 1, 2], [0, 2, 3, 4]],
          - the concatenated indices of every face, with face_offsets = F + 1 offsets
            (face f is faces[face_offsets[f]:face_offsets[f + 1]]), as Mesh.face_offsets.
        Indices are 0-based.  edge_sharpness: one value per face corner; vertex_sharpness:
        one per vertex.  fix_orientation flips faces so orientation agrees (closed components
        face outward); triangulate splits polygons into triangle fans (for Loop).
        The arrays are copied once into the mesh.  Raises subshade.Error naming the face,
        edge or vertex (faces with fewer than 3 corners, indices out of range, non-manifold
        edges or vertices, inconsistent orientation, non-finite coordinates, ...).
        """
        if face_offsets is not None:
            offsets = _uint32(face_offsets, "face offsets").reshape(-1)
            indices = _uint32(faces, "face indices").reshape(-1)
        else:
            offsets, indices = _faces_to_offsets(faces)
        d = _c.prepare_mesh(np.asarray(vertices, dtype=np.float64), offsets, indices,
                            edge_sharpness=None if edge_sharpness is None else np.asarray(edge_sharpness, np.float32),
                            vertex_sharpness=None if vertex_sharpness is None
                            else np.asarray(vertex_sharpness, np.float32),
                            fix_orientation=fix_orientation, triangulate=triangulate)
        return cls._from_dict(d)

    @classmethod
    def default(cls) -> "Mesh":
        """The library's built-in default mesh (the one `subshade demo` shades): a small closed
        mesh with extraordinary vertices of valence 3, 5 and 6 and a triangle-ringed pole."""
        return cls._from_dict(_c.default_mesh())

    @property
    def num_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def num_faces(self) -> int:
        return int(self.face_offsets.shape[0] - 1)

    @property
    def face_sizes(self) -> np.ndarray:
        """(F,) corners of each face."""
        return np.diff(self.face_offsets)

    @property
    def faces(self) -> Union[np.ndarray, List[np.ndarray]]:
        """The faces: an (F, k) uint32 view of face_indices when every face has k corners
        (always so after refinement), else a list of F index arrays."""
        sizes = self.face_sizes
        if len(sizes) and (sizes == sizes[0]).all():
            return self.face_indices.reshape(-1, int(sizes[0]))
        return np.split(self.face_indices, self.face_offsets[1:-1])

    def face_list(self) -> List[List[int]]:
        """The faces as a list of lists of int (for code that wants plain Python)."""
        idx = self.face_indices.tolist()
        off = self.face_offsets.tolist()
        return [idx[off[f]:off[f + 1]] for f in range(self.num_faces)]

    def info(self) -> Dict[str, Any]:
        """Counts and structure, as `subshade info`: vertices, faces, edges, corners,
        face_sizes {k: count}, valences_interior / valences_boundary {k: count}, unused,
        extraordinary {"catmark": indices, "loop": indices}, boundary_edges, boundary_loops,
        components, euler (V - E + F over used vertices), closed, genus (closed and
        connected meshes; else None), all_quads, all_triangles."""
        t = _c.topology(self.vertices, self.face_offsets, self.face_indices)
        edges = t["edges"]
        used = ~t["unused"]
        val = t["valence"]
        bnd = t["boundary"]
        sizes = self.face_sizes
        boundary_edges = int(t["boundary_edges"])
        comps = int(t["components"])
        loops = int(t["boundary_loops"])
        euler = int(used.sum()) - int(len(edges)) + self.num_faces
        closed = boundary_edges == 0
        return {
            "vertices": self.num_vertices,
            "faces": self.num_faces,
            "edges": int(len(edges)),
            "corners": int(len(self.face_indices)),
            "face_sizes": _histogram(sizes),
            "valences_interior": _histogram(val[used & ~bnd]),
            "valences_boundary": _histogram(val[used & bnd]),
            "unused": int((~used).sum()),
            "extraordinary": {"catmark": np.flatnonzero(t["extraordinary_catmark"]),
                              "loop": np.flatnonzero(t["extraordinary_loop"])},
            "boundary_edges": boundary_edges,
            "boundary_loops": loops,
            "components": comps,
            "euler": euler,
            "closed": closed,
            "genus": (2 - euler) // 2 if closed and comps == 1 else None,
            "all_quads": bool(len(sizes) and (sizes == 4).all()),
            "all_triangles": bool(len(sizes) and (sizes == 3).all()),
        }

    def save(self, path: Union[str, os.PathLike], *, normals: Optional[np.ndarray] = None,
             properties: Optional[Dict[str, np.ndarray]] = None, ascii: bool = False,
             double: bool = False) -> None:
        """Write OBJ, PLY or glTF 2.0 (.glb, .gltf; by the extension) through the library:
        written to a temporary name and renamed, never left half-written.  normals defaults
        to self.normals; properties (PLY and glTF, where a name becomes the attribute _NAME)
        maps names to one float64 value per vertex; ascii and double choose PLY text and
        float64 (OBJ numbers always round-trip exactly).  The texture coordinates, when the
        mesh has them, are written too (OBJ vt, PLY s t, glTF TEXCOORD_0)."""
        nrm = self.normals if normals is None else normals
        _c.write_mesh(path, self.vertices, self.face_offsets, self.face_indices, normals=nrm,
                      properties=properties, ascii=ascii, double=double, uvs=self.uvs, corner_uvs=self.corner_uvs)

    def _arrays(self) -> Dict[str, Any]:
        """The optional arrays the library's calls take with the faces."""
        return {"edge_sharpness": self.edge_sharpness, "vertex_sharpness": self.vertex_sharpness,
                "uvs": self.uvs, "corner_uvs": self.corner_uvs, "input_normals": self.input_normals,
                "corner_normals": self.corner_normals}

    def __repr__(self) -> str:
        src = f", source={self.source!r}" if self.source else ""
        nrm = ", with normals" if self.normals is not None else ""
        return f"<subshade.Mesh {self.num_vertices} vertices, {self.num_faces} faces{nrm}{src}>"


def read(path: Union[str, os.PathLike], *, fix_orientation: bool = False, triangulate: bool = False) -> Mesh:
    """Read an OBJ, PLY or OFF mesh and validate it (as every subshade command does).

    The format is chosen as the library does: content starting with "ply" is PLY, else the
    extension (.obj .ply .off), else content starting with OFF is OFF, anything else OBJ.
    fix_orientation flips faces so orientation agrees; triangulate splits polygons into
    triangle fans (for Loop).  Warnings (ignored statements, unused vertices) go through
    Python's warnings module and mesh.warnings.  Raises subshade.Error with the library's
    message, which names the place ("FILE:LINE: ...", or the face, edge or vertex).
    """
    d = _c.read_mesh(path, fix_orientation=fix_orientation, triangulate=triangulate)
    return Mesh._from_dict(d, source=os.fspath(path))


def _faces_to_offsets(faces: FacesLike):
    """(offsets uint32, indices uint32) from an (F, k) array or a list of index lists."""
    if isinstance(faces, np.ndarray) and faces.ndim == 2:
        f = _uint32(faces, "faces")
        k = f.shape[1]
        return np.arange(0, f.size + 1, k, dtype=np.uint32) if k else np.zeros(1, np.uint32), f.reshape(-1)
    try:
        lists = [np.asarray(f).reshape(-1) for f in faces]
    except (TypeError, ValueError) as e:
        raise Error(f"faces: expected an (F, k) array or a list of index lists: {e}") from None
    sizes = np.array([len(f) for f in lists], dtype=np.int64)
    offsets = np.zeros(len(lists) + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    indices = np.concatenate(lists) if lists else np.zeros(0, np.int64)
    return _uint32(offsets, "face offsets"), _uint32(indices, "face indices")


def _uint32(a, name: str) -> np.ndarray:
    a = np.asarray(a)
    if a.size and not np.issubdtype(a.dtype, np.integer):
        if not np.issubdtype(a.dtype, np.floating) or not np.array_equal(a, np.floor(a)):
            raise Error(f"{name}: expected integer indices (got {a.dtype})")
    if a.size and (a.min() < 0 or a.max() > 0xFFFFFFFE):
        bad = int(np.flatnonzero((a < 0) | (a > 0xFFFFFFFE))[0])
        raise Error(f"{name}: entry {bad} ({a.reshape(-1)[bad]}) is not a vertex index (0 .. 4294967294)")
    return np.ascontiguousarray(a, dtype=np.uint32)


def _histogram(values: np.ndarray) -> Dict[int, int]:
    k, c = np.unique(values, return_counts=True)
    return {int(a): int(b) for a, b in zip(k, c)}
