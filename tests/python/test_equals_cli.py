"""The package's numbers are the command's, bit for bit: the oracle is
build/subshade writing float64 PLY (--double) from the same mesh."""
import warnings

import numpy as np
import pytest

import subshade
from conftest import cube, grid, octahedron, read_ply, run_cli, xyz


def same_bits(a, b):
    """Equal as bytes (so -0.0 != 0.0 and NaN payloads count)."""
    a, b = np.ascontiguousarray(a, np.float64), np.ascontiguousarray(b, np.float64)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


MESHES = {
    "default": lambda: subshade.Mesh.default(),
    "cube": lambda: subshade.Mesh.from_arrays(*cube()),
    "octahedron": lambda: subshade.Mesh.from_arrays(*octahedron()),
    "open_grid": lambda: subshade.Mesh.from_arrays(*grid()),
}


@pytest.mark.parametrize("name", sorted(MESHES))
@pytest.mark.parametrize("boundary", ["corner", "edge"])
def test_subdivide_limit_equals_command(tmp_path, name, boundary):
    mesh = MESHES[name]()
    src = tmp_path / "in.obj"
    mesh.save(src)  # OBJ numbers are %.17g: the command reads the same doubles
    out = tmp_path / "out.ply"
    r = run_cli("subdivide", src, "-o", out, "--levels", 2, "--limit", "--double", "--boundary", boundary)
    assert r.returncode == 0, r.stderr
    props, faces = read_ply(out)
    got = subshade.subdivide(mesh, levels=2, limit=True, boundary=boundary)
    assert same_bits(got.vertices, xyz(props, ""))
    assert same_bits(got.normals, xyz(props, "n"))
    assert np.array_equal(got.faces, faces)


def test_subdivide_without_limit_equals_command(tmp_path, default_mesh):
    src, out = tmp_path / "in.obj", tmp_path / "out.ply"
    default_mesh.save(src)
    r = run_cli("subdivide", src, "-o", out, "--levels", 3, "--double")
    assert r.returncode == 0, r.stderr
    props, faces = read_ply(out)
    got = subshade.subdivide(default_mesh, levels=3)
    assert got.normals is None
    assert same_bits(got.vertices, xyz(props, ""))
    assert np.array_equal(got.faces, faces)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_shade_all_fields_equal_command(tmp_path, name):
    mesh = MESHES[name]()
    src, out = tmp_path / "in.obj", tmp_path / "out.ply"
    mesh.save(src)
    # --all-fields shades every approach with A3 at its lowest working level, the others at 0
    r = run_cli("shade", src, "-o", out, "--levels", 3, "--p", 0.5, "--all-fields", "--double")
    assert r.returncode == 0, r.stderr
    props, faces = read_ply(out)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        s = subshade.shade(mesh, fields="all", levels=3, p=0.5, weights_level="auto")
    # the same warnings, through Python's warnings module and in .warnings
    assert s.warnings and [str(w.message) for w in caught] == s.warnings
    assert all(w.category is subshade.SubshadeWarning for w in caught)
    # the command takes A3's lowest working level itself and says nothing of it
    assert "auto uses" not in r.stderr
    assert all(f"subshade shade: warning: {line}" in r.stderr for line in s.warnings if "auto uses" not in line)
    assert same_bits(s.positions, xyz(props, ""))
    assert same_bits(s.blended["A4"], xyz(props, "n"))
    assert same_bits(s.weight["A4"], props["weight"])
    assert same_bits(s.n_L, xyz(props, "nl_"))
    assert same_bits(s.n_S, xyz(props, "ns_"))
    for a in ("A1", "A2", "A3", "A4"):
        k = a.lower()
        assert same_bits(s.blended[a], xyz(props, k + "_")), a
        assert same_bits(s.weight[a], props[k + "_weight"]), a
    assert np.array_equal(s.faces, faces)


@pytest.mark.parametrize("options", [
    ("--normals-level", 1, "--weights-level", 1, "--average", "spherical"),
    ("--levels", 2, "--normals", "A2", "--boundary", "edge", "--threads", 2),
])
def test_shade_options_equal_command(tmp_path, options):
    mesh = subshade.Mesh.from_arrays(*grid(5))
    src, out = tmp_path / "in.obj", tmp_path / "out.ply"
    mesh.save(src)
    r = run_cli("shade", src, "-o", out, "--double", *options)
    assert r.returncode == 0, r.stderr
    props, _ = read_ply(out)
    o = dict(zip(options[::2], options[1::2]))
    field = o.get("--normals", "A4")
    s = subshade.shade(mesh, fields=(field,), levels=o.get("--levels", 3),
                       normals_level=o.get("--normals-level", 0), weights_level=o.get("--weights-level", 0),
                       average=o.get("--average", "linear"), boundary=o.get("--boundary", "corner"),
                       threads=o.get("--threads", 0))
    assert same_bits(s.positions, xyz(props, ""))
    assert same_bits(s.blended[field], xyz(props, "n"))
    assert same_bits(s.weight[field], props["weight"])


def test_p_per_vertex_equals_command_p_file(tmp_path, default_mesh):
    rng = np.random.default_rng(7)
    p = rng.uniform(0.25, 3.0, default_mesh.num_vertices)
    src, out, pfile = tmp_path / "in.obj", tmp_path / "out.ply", tmp_path / "p.txt"
    default_mesh.save(src)
    pfile.write_text("".join(f"{v} {x!r}\n" for v, x in enumerate(p.tolist())))
    r = run_cli("shade", src, "-o", out, "--p-file", pfile, "--double")
    assert r.returncode == 0, r.stderr
    props, _ = read_ply(out)
    s = subshade.shade(default_mesh, fields=("A4",), p=p)
    assert same_bits(s.weight["A4"], props["weight"])
    assert same_bits(s.blended["A4"], xyz(props, "n"))


def test_render_equals_command_png(tmp_path, default_mesh):
    src, out = tmp_path / "in.obj", tmp_path / "cli.png"
    default_mesh.save(src)
    r = run_cli("render", src, "-o", out, "--mode", "reflection", "--size", "160x120", "--view", "40,25",
                "--normals", "A4", "--p", 2, "--levels", 2, "--wire", "control")
    assert r.returncode == 0, r.stderr
    img = subshade.render(default_mesh, "A4", mode="reflection", size=(160, 120), view=(40, 25), p=2.0,
                          levels=2, wire="control")
    assert np.array_equal(img, subshade.read_png(out))


@pytest.mark.parametrize("name", sorted(MESHES) + ["two_cubes"])
def test_info_equals_command_json(tmp_path, name):
    import json
    if name == "two_cubes":
        v, f = cube()
        mesh = subshade.Mesh.from_arrays(np.vstack([v, v + 5]), np.vstack([f, f + 8]))
    else:
        mesh = MESHES[name]()
    src = tmp_path / "in.obj"
    mesh.save(src)
    r = run_cli("info", src, "--json")
    assert r.returncode == 0, r.stderr
    want = json.loads(r.stdout)
    got = mesh.info()
    for key in ("vertices", "faces", "edges", "corners", "euler"):
        assert got[key] == want[key], key
    assert got["unused"] == want["unused_vertices"]
    assert got["face_sizes"] == {int(k): v for k, v in want["face_sizes"].items()}
    assert got["valences_interior"] == {int(k): v for k, v in want["valence_interior"].items()}
    assert got["valences_boundary"] == {int(k): v for k, v in want["valence_boundary"].items()}
    for s in ("catmark", "loop"):
        ev = want["extraordinary_" + s]
        assert len(got["extraordinary"][s]) == ev["count"]
        assert got["extraordinary"][s][:20].tolist() == ev["first"]
    assert got["boundary_loops"] == len(want["boundary_loops"])
    assert got["components"] == len(want["components"])
    if got["genus"] is not None:
        assert got["genus"] == want["components"][0]["genus"]
