"""Bad input raises subshade.Error (a ValueError) with the library's
message, which names the place; nothing is left behind."""
import numpy as np
import pytest

import subshade
from conftest import cube, octahedron


def test_error_is_a_value_error_with_a_code(tmp_path):
    assert issubclass(subshade.Error, ValueError)
    with pytest.raises(subshade.Error) as e:
        subshade.read(tmp_path / "missing.obj")
    assert e.value.code == "SS_ERR_IO" and "missing.obj" in str(e.value)


def test_parse_error_names_file_and_line(tmp_path):
    p = tmp_path / "bad.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")
    with pytest.raises(subshade.Error, match=r"bad\.obj:4:") as e:
        subshade.read(p)
    assert e.value.code == "SS_ERR_PARSE"


def test_index_out_of_range_names_the_face():
    v, f = cube()
    f = f.copy()
    f[3, 2] = 99
    with pytest.raises(subshade.Error, match="face 3") as e:
        subshade.Mesh.from_arrays(v, f)
    assert "99" in str(e.value)


def test_non_manifold_edge_is_refused():
    v, f = octahedron()
    with pytest.raises(subshade.Error, match="edge") as e:
        subshade.Mesh.from_arrays(np.vstack([v, [[2, 2, 2]]]), np.vstack([f, [[0, 2, 6]]]))
    assert e.value.code == "SS_ERR_TOPOLOGY"


def test_inconsistent_orientation_fails_unless_fixed():
    v, f = cube()
    f = f.copy()
    f[2] = f[2][::-1]
    with pytest.raises(subshade.Error, match="orient"):
        subshade.Mesh.from_arrays(v, f)
    m = subshade.Mesh.from_arrays(v, f, fix_orientation=True)
    assert any("flip" in w or "orient" in w for w in m.warnings)


def test_bad_shapes_and_values_are_named():
    v, f = cube()
    with pytest.raises(subshade.Error, match=r"vertices: expected shape \(n, 3\)"):
        subshade.Mesh.from_arrays(v[:, :2], f)
    with pytest.raises(subshade.Error, match="not finite|finite|absurd"):
        subshade.Mesh.from_arrays(np.where(np.arange(24).reshape(8, 3) == 4, np.nan, v), f)
    with pytest.raises(subshade.Error, match="integer"):
        subshade.Mesh.from_arrays(v, f + 0.5)


def test_shading_options_are_checked(default_mesh):
    with pytest.raises(subshade.Error, match="levels must be"):
        subshade.shade(default_mesh, levels=13)
    with pytest.raises(subshade.Error, match="p must be"):
        subshade.shade(default_mesh, p=0)
    with pytest.raises(subshade.Error, match="one value per control vertex"):
        subshade.shade(default_mesh, p=np.ones(3))
    p = np.ones(default_mesh.num_vertices)
    p[4] = -1
    with pytest.raises(subshade.Error, match="vertex 4"):  # the library's own check names the vertex
        subshade.shade(default_mesh, p=p)
    with pytest.raises(subshade.Error, match="normals_level 4 is above levels 3"):
        subshade.shade(default_mesh, normals_level=4)
    with pytest.raises(subshade.Error, match="field must be one of"):
        subshade.shade(default_mesh, fields=("A5",))
    with pytest.raises(subshade.Error, match="average must be one of linear, spherical"):
        subshade.shade(default_mesh, average="cubic")


def test_a3_without_separated_evs_names_the_face_and_the_level(default_mesh):
    with pytest.raises(subshade.Error, match=r"face .*level") as e:
        subshade.shade(default_mesh, fields=("A3",), weights_level=0)
    assert e.value.code == "SS_ERR_ARG"


def test_loop_on_quads_is_refused():
    with pytest.raises(subshade.Error, match="face") as e:
        subshade.subdivide(subshade.Mesh.from_arrays(*cube()), scheme="loop")
    assert e.value.code == "SS_ERR_SCHEME"


def test_memory_budget_refuses_huge_jobs(default_mesh):
    with pytest.raises(subshade.Error, match="memory budget"):
        subshade.subdivide(default_mesh, levels=12, max_memory=1 << 20)
    with pytest.raises(subshade.Error, match="memory budget"):
        subshade.shade(default_mesh, levels=6, max_memory=1 << 20)
    with pytest.raises(subshade.Error, match="memory budget"):  # the default: half the machine
        subshade.shade(default_mesh, levels=12)
    assert subshade.shade(default_mesh, levels=2, max_memory=1 << 30).levels == 2


def test_failed_writes_leave_nothing(tmp_path, default_mesh):
    with pytest.raises(subshade.Error, match="must end in|extension|\\.xyz"):
        default_mesh.save(tmp_path / "out.xyz")
    with pytest.raises(subshade.Error, match="nodir"):
        default_mesh.save(tmp_path / "nodir" / "out.obj")
    assert list(tmp_path.iterdir()) == []


def test_render_options_are_checked(default_mesh):
    s = subshade.shade(default_mesh, fields=("A4",), levels=1)
    with pytest.raises(subshade.Error, match="mode must be one of"):
        subshade.render(s, mode="xray")
    with pytest.raises(subshade.Error, match="nL was not computed"):
        subshade.render(s, "nL")
    with pytest.raises(subshade.Error, match="samples"):
        subshade.render(s, size=(16, 16), samples=5)
