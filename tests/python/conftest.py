"""Shared helpers of the Python package's tests: shapes built in code, the
`subshade` command of the same build, and a reader for its PLY output."""
import os
import subprocess

import numpy as np
import pytest

import subshade

BUILD = os.environ.get("SS_BUILD", "build")
CLI = os.path.join(BUILD, "subshade")


def run_cli(*args):
    """Run build/subshade; returns the CompletedProcess (text output)."""
    if not os.access(CLI, os.X_OK):
        pytest.fail(f"{CLI} is not built: the bit-for-bit oracle is missing")
    return subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=600)


def read_ply(path):
    """(vertex properties {name: float64 array}, faces (F, k) int array) of a
    binary little-endian PLY with double vertex properties, as ss_write_ply writes them."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode().splitlines()
    assert header[1] == "format binary_little_endian 1.0", header[1]
    names, nv, nf = [], 0, 0
    for line in header:
        w = line.split()
        if w[:2] == ["element", "vertex"]:
            nv = int(w[2])
        elif w[:2] == ["element", "face"]:
            nf = int(w[2])
        elif w[0] == "property" and w[1] == "double":
            names.append(w[2])
        elif w[0] == "property" and w[1] != "list":
            raise AssertionError(f"not a double property: {line}")
    vert = np.frombuffer(data, dtype="<f8", count=nv * len(names), offset=end).reshape(nv, len(names))
    off = end + vert.nbytes
    k = data[off] if nf else 0
    rec = np.dtype([("n", "u1"), ("v", "<i4", (k,))])
    faces = np.frombuffer(data, dtype=rec, count=nf, offset=off)
    assert (faces["n"] == k).all()
    assert off + faces.nbytes == len(data)
    return {n: np.ascontiguousarray(vert[:, i]) for i, n in enumerate(names)}, faces["v"]


def xyz(props, prefix):
    """The (n, 3) array of properties prefix+x, y, z."""
    return np.stack([props[prefix + a] for a in "xyz"], axis=1)


def cube():
    v = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                  [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)
    f = np.array([[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])
    return v, f


def octahedron():
    v = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
    f = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])
    return v, f


def grid(n=4, bump=True):
    """An open n x n quad patch, the middle lifted (boundary and corners)."""
    ij = np.array([(i, j) for j in range(n + 1) for i in range(n + 1)], dtype=np.float64)
    z = np.exp(-((ij[:, 0] - n / 2) ** 2 + (ij[:, 1] - n / 2) ** 2) / n) if bump else np.zeros(len(ij))
    v = np.column_stack([ij, z])
    f = [[j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i]
         for j in range(n) for i in range(n)]
    return v, np.array(f)


def torus(a=6, b=4):
    """A closed quad torus of a x b faces (genus 1, every vertex regular)."""
    u, w = np.meshgrid(np.arange(a) * 2 * np.pi / a, np.arange(b) * 2 * np.pi / b, indexing="ij")
    r = 2 + np.cos(w)
    v = np.column_stack([(r * np.cos(u)).ravel(), (r * np.sin(u)).ravel(), np.sin(w).ravel()])
    idx = lambda i, j: (i % a) * b + (j % b)  # noqa: E731
    f = [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)] for i in range(a) for j in range(b)]
    return v, np.array(f)


@pytest.fixture
def default_mesh():
    return subshade.Mesh.default()
