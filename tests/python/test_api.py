"""The package's documented shapes, dtypes and behaviour: meshes, shading
fields, p per vertex, pictures, the eigen-analysis and smoothness."""
import math

import numpy as np
import pytest

import subshade
from conftest import cube, grid, octahedron, torus


def c_float64(a, shape):
    return isinstance(a, np.ndarray) and a.dtype == np.float64 and a.flags.c_contiguous and a.shape == shape


def test_mesh_arrays_have_documented_shapes(default_mesh):
    m = default_mesh
    assert c_float64(m.vertices, (20, 3))
    assert m.face_offsets.dtype == np.uint32 and m.face_offsets.shape == (23,) and m.face_offsets[0] == 0
    assert m.face_indices.dtype == np.uint32 and m.face_indices.shape == (int(m.face_offsets[-1]),)
    assert isinstance(m.faces, list) and len(m.faces) == 22  # triangles and quads: a list
    assert m.face_list()[0] == m.faces[0].tolist()


def test_from_arrays_accepts_every_face_form():
    v, f = cube()
    a = subshade.Mesh.from_arrays(v, f)
    b = subshade.Mesh.from_arrays(v.tolist(), f.tolist())
    c = subshade.Mesh.from_arrays(v, f.reshape(-1), face_offsets=np.arange(0, 25, 4))
    for m in (a, b, c):
        assert np.array_equal(m.vertices, v) and np.array_equal(m.face_indices, f.reshape(-1))
        assert m.faces.shape == (6, 4) and m.faces.dtype == np.uint32
    mixed = subshade.Mesh.from_arrays(np.vstack([v, [[0, 0, 2]]]),
                                      [[0, 3, 2, 1], [4, 5, 8], [5, 6, 8], [6, 7, 8], [7, 4, 8], [0, 1, 5, 4],
                                       [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])
    assert mixed.face_sizes.tolist() == [4, 3, 3, 3, 3, 4, 4, 4, 4]


def test_info_counts_and_genus():
    c = subshade.Mesh.from_arrays(*cube()).info()
    assert (c["vertices"], c["edges"], c["faces"], c["euler"], c["genus"]) == (8, 12, 6, 2, 0)
    assert c["valences_interior"] == {3: 8} and c["all_quads"] and c["closed"]
    assert c["extraordinary"]["catmark"].tolist() == list(range(8))
    t = subshade.Mesh.from_arrays(*torus()).info()
    assert (t["euler"], t["genus"], t["components"]) == (0, 1, 1)
    assert len(t["extraordinary"]["catmark"]) == 0
    g = subshade.Mesh.from_arrays(*grid(3)).info()
    assert (g["boundary_loops"], g["boundary_edges"], g["closed"], g["genus"]) == (1, 12, False, None)
    v, f = cube()
    two = subshade.Mesh.from_arrays(np.vstack([v, v + 5]), np.vstack([f, f + 8])).info()
    assert two["components"] == 2


def test_read_keeps_sharpness_and_warns_on_unused_vertices(tmp_path):
    p = tmp_path / "tagged.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\n"
                 "fs 1 2 0 0.5\nf 1 2 3 4\nt corner 1/1/0 2 3.0\n")
    with pytest.warns(subshade.SubshadeWarning, match="unused"):
        m = subshade.read(p)
    # the ssss rule: value j of the line belongs to the edge (v[j-2], v[j-1]), at corner j - 2
    assert m.edge_sharpness.dtype == np.float32 and m.edge_sharpness.tolist() == [0, 0.5, 1, 2]
    assert m.vertex_sharpness.tolist() == [0, 0, 3, 0, 0]
    assert m.face_lines.tolist() == [7] and m.source == str(p)
    assert any("unused" in w for w in m.warnings)


def test_subdivide_shapes_and_counts():
    m = subshade.Mesh.from_arrays(*cube())
    s = subshade.subdivide(m, levels=2)
    assert c_float64(s.vertices, (98, 3)) and s.faces.shape == (96, 4) and s.normals is None
    lim = subshade.subdivide(m, levels=2, limit=True)
    assert c_float64(lim.normals, (98, 3))
    assert np.allclose(np.linalg.norm(lim.normals, axis=1), 1.0)
    o = subshade.subdivide(subshade.Mesh.from_arrays(*octahedron()), levels=1)  # auto: Loop
    assert o.faces.shape == (32, 3) and o.vertices.shape == (18, 3)


def test_shade_fields_have_documented_shapes(default_mesh):
    s = subshade.shade(default_mesh)
    n = s.positions.shape[0]
    assert c_float64(s.positions, (n, 3)) and c_float64(s.n_L, (n, 3)) and c_float64(s.n_S, (n, 3))
    assert set(s.weight) == {"A4"} and set(s.blended) == {"A4"} and s.weights_level == {"A4": 0}
    assert c_float64(s.weight["A4"], (n,)) and c_float64(s.blended["A4"], (n, 3))
    assert s.faces.shape == (s.face_offsets.shape[0] - 1, 4) and s.faces.dtype == np.uint32
    assert (s.scheme, s.levels, s.p) == ("catmark", 3, 1.0)
    assert np.allclose(np.linalg.norm(s.blended["A4"], axis=1), 1.0)
    only = subshade.shade(default_mesh, fields=("A2",), levels=2)
    assert only.n_L is None and only.n_S is None and set(only.blended) == {"A2"}


def test_the_result_arrays_are_owned_by_numpy_not_copies(default_mesh):
    s = subshade.shade(default_mesh, fields=("A4",))
    w = s.weight["A4"]
    # the library's malloc'd buffer, kept alive by its numpy base (a capsule), writable
    assert w.base is not None and type(w.base).__name__ == "PyCapsule" and w.flags.writeable
    del s
    assert np.isfinite(w).all()


def sparse_evs():
    """The cube refined three times: 8 extraordinary vertices (0..7) far apart."""
    return subshade.subdivide(subshade.Mesh.from_arrays(*cube()), levels=3)


def test_blend_is_n_l_outside_the_support_and_n_s_inside():
    s = subshade.shade(sparse_evs(), levels=2)
    w = s.weight["A4"]
    assert (w == 0).any() and (w > 1 - 1e-12).any()
    # outside the support n_B is n_L bit for bit; where b^p is 1 it is n_S
    assert np.array_equal(s.blended["A4"][w == 0], s.n_L[w == 0])
    assert np.allclose(s.blended["A4"][w > 1 - 1e-12], s.n_S[w > 1 - 1e-12], rtol=0, atol=1e-11)


def test_p_per_vertex_constant_equals_global_p(default_mesh):
    a = subshade.shade(default_mesh, fields=("A4",), p=0.5)
    b = subshade.shade(default_mesh, fields=("A4",), p=np.full(default_mesh.num_vertices, 0.5))
    assert np.array_equal(a.weight["A4"], b.weight["A4"])
    assert np.array_equal(a.blended["A4"], b.blended["A4"])


def test_p_per_vertex_is_local():
    """A larger p at one extraordinary vertex lowers b^p (where 0 < b < 1) only near it."""
    m = sparse_evs()
    p = np.ones(m.num_vertices)
    p[0] = 4.0
    base = subshade.shade(m, fields=("A2",), levels=2, p=1.0)
    loc = subshade.shade(m, fields=("A2",), levels=2, p=p)
    wb, wl = base.weight["A2"], loc.weight["A2"]
    # elsewhere the refined p is 1 up to rounding (affine masks of ones)
    changed = np.abs(wl - wb) > 1e-12
    assert changed.any() and (wl[changed] < wb[changed]).all()
    assert np.array_equal(wl[wb == 0], wb[wb == 0])
    # every vertex that changed is nearer to EV 0 than to the other seven
    d = np.linalg.norm(base.positions[:, None, :] - base.positions[None, :8, :], axis=2)
    assert (d[changed].argmin(axis=1) == 0).all()


def test_levels_zero_shades_the_control_mesh():
    m = subshade.Mesh.from_arrays(*torus(8, 6))
    s = subshade.shade(m, levels=0, fields=("nL",))
    assert s.levels == 0 and s.positions.shape == (48, 3)


def test_shade_saves_glb_with_the_weight_attribute(tmp_path, default_mesh):
    import json
    import struct
    s = subshade.shade(default_mesh, levels=2)
    path = tmp_path / "out.glb"
    s.save(path, "A4")
    data = path.read_bytes()
    magic, version, length, jlen, jtype = struct.unpack_from("<4sIIII", data)
    assert (magic, version, length, jtype) == (b"glTF", 2, len(data), 0x4E4F534A)
    doc = json.loads(data[20:20 + jlen])
    attrs = doc["meshes"][0]["primitives"][0]["attributes"]
    assert set(attrs) == {"POSITION", "NORMAL", "_WEIGHT"}
    bin_at = 20 + jlen + 8
    def accessor(name):
        a = doc["accessors"][attrs[name]]
        v = doc["bufferViews"][a["bufferView"]]
        n = {"SCALAR": 1, "VEC3": 3}[a["type"]]
        return np.frombuffer(data, "<f4", a["count"] * n, bin_at + v["byteOffset"]).reshape(a["count"], n)
    assert np.array_equal(accessor("POSITION"), s.positions.astype(np.float32))
    assert np.array_equal(accessor("_WEIGHT")[:, 0], s.weights("A4").astype(np.float32))


def test_render_gives_an_rgb_image_that_saves_as_png(tmp_path, default_mesh):
    s = subshade.shade(default_mesh, fields=("nL", "A4"), levels=2)
    for mode in ("shaded", "isophotes", "reflection", "weights", "angle", "ev"):
        img = subshade.render(s, "A4", mode=mode, size=(64, 48))
        assert isinstance(img, subshade.Image) and img.shape == (48, 64, 3) and img.dtype == np.uint8
        assert img.std() > 0, mode
    img.save(tmp_path / "ev.png")
    assert np.array_equal(subshade.read_png(tmp_path / "ev.png"), img)
    flat = subshade.render(subshade.subdivide(default_mesh, limit=True), None, mode="shaded", size=(32, 32))
    assert flat.shape == (32, 32, 3)


def stam(n, k=1):
    c = math.cos(2 * math.pi * k / n)
    return (5 + c + math.cos(math.pi * k / n) * math.sqrt(2 * (9 + c))) / 16


def test_eigen_lambda_matches_closed_forms_and_theorem_ratio():
    e = subshade.eigen("catmark", [3, 5, 6, 8], p=[0.5, 1, 2])
    assert np.allclose(e["lambda"], [stam(n) for n in (3, 5, 6, 8)], rtol=0, atol=1e-12)
    assert e["ratio"].shape == (4, 3) and e["holds"].dtype == np.bool_
    assert np.allclose(e["ratio"], e["mu"][:, None] ** (e["p"][None, :] + 1) / e["lambda"][:, None] ** 2)
    assert e["spectra"][0]["values"].dtype == np.complex128
    loop = subshade.eigen("loop", 7, p=1)
    assert abs(loop["lambda"][0] - (3 / 8 + math.cos(2 * math.pi / 7) / 4)) < 1e-12


def test_smoothness_reports_every_extraordinary_point(default_mesh):
    r = subshade.smoothness(default_mesh, from_level=2, to_level=4)
    evs = default_mesh.info()["extraordinary"]["catmark"].tolist()
    assert [pt["vertex"] for pt in r["points"]] == evs
    assert all(r["fields"].values())
    pt = r["points"][0]
    assert pt["deriv"].shape == (6, 3) and pt["not_c1"].shape == (6,) and pt["not_c1"].dtype == np.bool_
    e = subshade.eigen("catmark", pt["valence"], p=1)
    assert pt["expected"] == pytest.approx(e["mu"][0] / e["lambda"][0] ** 2, rel=1e-12)


def test_help_is_the_manual():
    for f in (subshade.shade, subshade.subdivide, subshade.render, subshade.read, subshade.eigen,
              subshade.smoothness, subshade.Mesh.from_arrays):
        assert f.__doc__ and len(f.__doc__) > 200, f.__name__
    assert "weights_level" in subshade.shade.__doc__ and "p_crit" in subshade.eigen.__doc__
