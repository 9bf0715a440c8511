"""Sharp features, texture coordinates and file normals through the package: sectors of a
sharp cube, a UV cube's refined uvs, input normals, the new shade options, and what save()
writes, each against the command or a closed form."""
import re

import numpy as np
import pytest

import subshade
from conftest import run_cli

CUBE_V = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
CROSS_VT = "".join(f"vt {u / 4!r} {v / 3!r}\n" for v in (1, 2) for u in range(5)) + \
    "vt 0.25 1\nvt 0 1\nvt 0.25 0\nvt 0 0\n"
CROSS_F = ("f 1/1 4/14 3/13 2/2\nf 5/6 6/7 7/11 8/12\nf 1/1 2/2 6/7 5/6\nf 2/2 3/3 7/8 6/7\n"
           "f 3/3 4/4 8/9 7/8\nf 4/4 1/5 5/10 8/9\n")
SHARP = "t crease 24/1/0 0 1 1 2 2 3 3 0 4 5 5 6 6 7 7 4 0 4 1 5 2 6 3 7 10\n"


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return p


def face_normals(s):
    """Unit Newell normal of each level-L face (all quads)."""
    p = s.positions[s.faces]
    q = np.roll(p, -1, axis=1)
    n = np.stack([((p[..., 1] - q[..., 1]) * (p[..., 2] + q[..., 2])).sum(1),
                  ((p[..., 2] - q[..., 2]) * (p[..., 0] + q[..., 0])).sum(1),
                  ((p[..., 0] - q[..., 0]) * (p[..., 1] + q[..., 1])).sum(1)], axis=1)
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def test_read_keeps_uvs_and_file_normals(tmp_path):
    faces = re.sub(r"(\d+/\d+)", r"\1/1", CROSS_F)  # every corner: v/vt/1
    m = subshade.read(write(tmp_path, "c.obj", CUBE_V + CROSS_VT + "vn 0 0 -2\n" + faces))
    assert m.input_normals.tolist() == [[0, 0, -2]] and m.corner_normals.tolist() == [0] * 24
    assert m.uvs.shape == (14, 2) and m.uvs.dtype == np.float64 and m.corner_uvs.shape == (24,)
    assert m.uvs[m.corner_uvs[1]].tolist() == [0.0, 0.0]  # corner 1 names vt 14
    plain = subshade.read(write(tmp_path, "p.obj", CUBE_V + "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\n"
                                "f 3 4 8 7\nf 4 1 5 8\n"))
    assert plain.uvs is None and plain.corner_uvs is None and plain.input_normals is None
    n = subshade.read(write(tmp_path, "n.obj", CUBE_V + "vn 0 0 -2\nvn 0 0 1\n" +
                            "f 1//1 4//1 3//1 2//1\nf 5//2 6//2 7//2 8//2\nf 1//1 2//1 6//1 5//1\n"
                            "f 2//1 3//1 7//1 6//1\nf 3//1 4//1 8//1 7//1\nf 4//1 1//1 5//1 8//1\n"))
    assert n.input_normals.tolist() == [[0, 0, -2], [0, 0, 1]]  # as read, not normalised
    assert n.corner_normals.tolist() == [0] * 4 + [1] * 4 + [0] * 16


def test_sharp_cube_has_one_sector_per_face_corner_with_face_normals(tmp_path):
    m = subshade.read(write(tmp_path, "s.obj", CUBE_V + CROSS_VT + CROSS_F + SHARP))
    s = subshade.shade(m, fields="all", levels=2, weights_level="auto")
    assert s.num_vertices == 98 and s.num_sectors == 150  # 6 faces of 5 x 5 vertices each
    assert s.sector_vertex.dtype == np.uint32 and s.sector_vertex.shape == (150,)
    assert s.sector_vertex[:98].tolist() == list(range(98))
    assert s.corner_sector.shape == (384,) and s.corner_sector.max() == 149
    assert (s.sector_vertex[s.corner_sector] == s.face_indices).all()
    fn = np.repeat(face_normals(s), 4, axis=0)
    for field in ("nL", "nS", "A1", "A2", "A3", "A4"):
        n = s.normals(field)
        assert n.shape == (150, 3)
        assert np.abs(n[s.corner_sector] - fn).max() < 1e-12, field
    assert s.weights("nS").shape == (150,) and s.weight["A4"].shape == (150,)
    assert s.face_parent.tolist() == [f // 16 for f in range(96)]
    # the mesh's sharpness reaches shade: without it nothing is split
    smooth = subshade.shade(subshade.read(write(tmp_path, "u.obj", CUBE_V + CROSS_VT + CROSS_F)), levels=2)
    assert smooth.num_sectors == 98 and smooth.sector_vertex is None and smooth.corner_sector is None


def test_sharp_weights_choose_the_extraordinary_sectors(tmp_path):
    m = subshade.read(write(tmp_path, "s.obj", CUBE_V + CROSS_VT + CROSS_F + SHARP))
    w = {k: subshade.shade(m, fields="A2", levels=2, sharp_weights=k).weight["A2"]
         for k in ("theory", "regular", "boundary", "zero")}
    # a cube corner is three one-face corner sectors: regular by Theorem 1 (b = 0); "regular"
    # takes valence 3 as an interior EV, "boundary" as a regular boundary vertex, "zero" never
    assert w["theory"].max() == 0 and w["zero"].max() == 0 and w["boundary"].max() == 0
    assert w["regular"].max() == 1
    with pytest.raises(subshade.Error, match="sharp_weights"):
        subshade.shade(m, sharp_weights="sharp")


def test_uv_cube_uvs_equal_the_command_for_every_mode(tmp_path):
    path = write(tmp_path, "uv.obj", CUBE_V + CROSS_VT + CROSS_F)
    m = subshade.read(path)
    got = {}
    for mode in ("all", "none", "corners-only", "corners-plus1", "corners-plus2", "boundaries"):
        s = subshade.shade(m, levels=2, uv_linear=mode)
        assert s.uvs.dtype == np.float64 and s.uvs.shape[1] == 2 and s.corner_uvs.shape == (384,)
        out = tmp_path / "o.obj"
        r = run_cli("shade", path, "-o", out, "--levels", 2, "--uv-linear", mode)
        assert r.returncode == 0, r.stderr
        back = subshade.read(out)
        assert np.array_equal(back.uvs[back.corner_uvs], s.uvs[s.corner_uvs]), mode
        got[mode] = s.uvs[s.corner_uvs]
    # linear: every corner's uv is bilinear in its control face, on the quarter grid of each face
    a = got["all"]
    assert np.abs(a[:, 0] * 16 - np.round(a[:, 0] * 16)).max() < 1e-12
    assert np.abs(a[:, 1] * 12 - np.round(a[:, 1] * 12)).max() < 1e-12
    assert not np.array_equal(got["none"], a)
    with pytest.raises(subshade.Error, match="uv_linear"):
        subshade.shade(m, uv_linear="smooth")


def test_save_writes_split_normals_and_uvs_as_the_command(tmp_path):
    path = write(tmp_path, "s.obj", CUBE_V + CROSS_VT + CROSS_F + SHARP)
    s = subshade.shade(subshade.read(path), levels=2)
    for ext in ("obj", "ply"):
        mine, theirs = tmp_path / f"mine.{ext}", tmp_path / f"cli.{ext}"
        s.save(mine, "A4", double=True)
        r = run_cli("shade", path, "-o", theirs, "--levels", 2, "--double")
        assert r.returncode == 0, r.stderr
        a, b = mine.read_bytes(), theirs.read_bytes()
        # the command adds its provenance (OBJ # lines, PLY comments); the rest is the same bytes
        strip = lambda t: b"\n".join(x for x in t.split(b"\n") if not x.startswith((b"#", b"comment")))  # noqa: E731
        assert strip(a) == strip(b), ext


def test_input_normals_drive_n_S(tmp_path):
    m = subshade.read(write(tmp_path, "c.obj", CUBE_V + "".join(
        f"vn {x} {y} {z}\n" for x, y, z in
        [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1), (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)]) +
        "f 1//1 4//4 3//3 2//2\nf 5//5 6//6 7//7 8//8\nf 1//1 2//2 6//6 5//5\nf 2//2 3//3 7//7 6//6\n"
        "f 3//3 4//4 8//8 7//7\nf 4//4 1//1 5//5 8//8\n"))
    area = subshade.shade(m, fields="nS", levels=2)
    given = subshade.shade(m, fields="nS", levels=2, normals_from="input")
    # the cube's area normals are its corners' diagonals: the same start, the same n_S
    assert np.abs(given.n_S - area.n_S).max() < 1e-15
    m.input_normals[0] = [0, 0, -1]  # one authored normal changed: n_S moves near vertex 0 only
    moved = subshade.shade(m, fields="nS", levels=2, normals_from="input")
    d = np.abs(moved.n_S - area.n_S).max(axis=1)
    assert d[0] > 1e-3 and d[6] == 0  # the opposite corner is out of reach
    with pytest.raises(subshade.Error):
        subshade.shade(subshade.read(write(tmp_path, "p.obj", CUBE_V + CROSS_VT + CROSS_F)), normals_from="input")


def test_subdivide_applies_the_mesh_sharpness_as_the_command(tmp_path):
    path = write(tmp_path, "s.obj", CUBE_V + CROSS_VT + CROSS_F + SHARP)
    m = subshade.read(path)
    out = tmp_path / "o.obj"
    r = run_cli("subdivide", path, "-o", out, "--levels", 2)
    assert r.returncode == 0, r.stderr
    sub = subshade.subdivide(m, levels=2)
    assert np.array_equal(sub.vertices, subshade.read(out).vertices)
    # infinitely sharp everywhere: the refined cube keeps its faces flat
    assert np.abs(np.abs(sub.vertices).max(axis=1) - 1).max() == 0


def test_render_of_a_sharp_cube_equals_the_command(tmp_path):
    path = write(tmp_path, "s.obj", CUBE_V + CROSS_VT + CROSS_F + SHARP)
    out = tmp_path / "cli.png"
    r = run_cli("render", path, "-o", out, "--mode", "shaded", "--size", "160x120", "--view", "40,25",
                "--normals", "A4", "--levels", 2)
    assert r.returncode == 0, r.stderr
    img = subshade.render(subshade.read(path), "A4", mode="shaded", size=(160, 120), view=(40, 25), levels=2)
    assert np.array_equal(img, subshade.read_png(out))
    # per-sector normals: the flat faces render flat, unlike the smooth cube's
    smooth = subshade.render(subshade.read(write(tmp_path, "u.obj", CUBE_V + CROSS_VT + CROSS_F)), "A4",
                             mode="shaded", size=(160, 120), view=(40, 25), levels=2)
    assert not np.array_equal(img, smooth)
