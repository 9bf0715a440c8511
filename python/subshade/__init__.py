"""subshade: Smooth Blended Subdivision Shading (Bakker, Barendrecht, Kosinka) from numpy.

A thin layer over the C library libsubshade: every number comes from the library and equals
what the `subshade` command computes, bit for bit.

    import subshade
    mesh = subshade.read("spot.obj")                  # or Mesh.from_arrays(V, F), Mesh.default()
    s = subshade.shade(mesh, fields=("nL", "nS", "A4"), levels=3, p=0.5)
    s.positions, s.n_L, s.n_S, s.weight["A4"], s.blended["A4"]   # float64 (n, 3) / (n,)
    subshade.render(s, "A4", mode="isophotes").save("a4.png")

Functions: read, subdivide, shade, render, read_png, eigen, smoothness; classes: Mesh, Shade,
Image; errors: Error (a ValueError with the library's message, which names the place);
warnings: SubshadeWarning through Python's warnings module.  Arrays going in may be any
numeric arrays (converted once when they are not C-contiguous float64 / uint32); arrays
coming out are C-contiguous float64 (positions and normals (n, 3)), uint32 (faces) and
uint8 (images), owned by numpy.  Long calls release the GIL.
"""
from ._subshade import Error
from ._common import SubshadeWarning
from ._mesh import Mesh, read
from ._shade import Shade, shade, subdivide
from ._render import Image, read_png, render
from ._analysis import eigen, smoothness

__all__ = ["Error", "SubshadeWarning", "Mesh", "read", "Shade", "shade", "subdivide", "Image", "read_png",
           "render", "eigen", "smoothness"]
