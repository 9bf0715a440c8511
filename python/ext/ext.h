/* python/ext/ext.h - what the files of the _subshade extension module share:
 * the exception, numpy conversions in and out, and the mesh borrowed from
 * numpy arrays.  The module talks to libsubshade through its public headers
 * only, so a change of a struct's layout is a compile error, not silent
 * corruption (the reason this is a C extension rather than ctypes). */
#ifndef SS_PY_EXT_H
#define SS_PY_EXT_H
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL ss_py_ARRAY_API
#ifndef SS_PY_MODULE_MAIN
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "subshade.h"

/* subshade.Error (a ValueError), created by the module. */
extern PyObject *ss_py_error;

/* Raise subshade.Error with the library's message (or the code's default)
 * and the result's name in .code; returns NULL for `return ss_py_raise(..)`. */
PyObject *ss_py_raise(ss_result r, const ss_error *err);
/* Raise subshade.Error with a message of our own (argument checks). */
PyObject *ss_py_fail(const char *fmt, ...);

/* A malloc'd buffer handed to numpy without a copy: the array owns it and
 * free()s it when collected.  data may be NULL only when the size is 0.
 * On failure data is freed and NULL returned (exception set). */
PyObject *ss_py_own(void *data, int nd, const npy_intp *dims, int type);

/* obj as a C-contiguous, aligned array of `type` (a new reference; a copy
 * only when obj is not already one), checked to have `cols` columns when
 * cols > 0 ((n, cols), or flat with a multiple of cols) and n rows when
 * n >= 0.  name is used in messages.  NULL with an exception set. */
PyArrayObject *ss_py_in(PyObject *obj, int type, npy_intp cols, npy_intp n, const char *name);
/* The same, with None giving NULL and no error (check PyErr_Occurred). */
PyArrayObject *ss_py_in_opt(PyObject *obj, int type, npy_intp cols, npy_intp n, const char *name);

/* A list of str from warnings (new reference). */
PyObject *ss_py_warnings(const ss_warnings *w);

/* A mesh whose arrays are borrowed from numpy arrays (no copies). */
typedef struct ss_py_mesh {
    ss_mesh mesh;
    PyArrayObject *positions, *face_start, *face_verts, *edge_sharpness, *vertex_sharpness;
    PyArrayObject *uvs, *corner_uvs, *normals, *corner_normals;
} ss_py_mesh;

/* Borrow (positions (n,3) float64, face_start (F+1) uint32, face_verts
 * uint32, edge_sharpness float32 or None, vertex_sharpness float32 or None)
 * into m and validate it (ss_mesh_validate, nothing modified).  Returns 0,
 * or -1 with subshade.Error set.  Release with ss_py_mesh_release. */
int ss_py_mesh_borrow(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *es, PyObject *vs);
/* The same with every array from kw (a dict, or NULL): the required three as arguments, then
 * edge_sharpness, vertex_sharpness, uvs ((k, 2) float64) with corner_uvs (C uint32), and
 * input_normals ((k, 3) float64) with corner_normals (C uint32), each None or absent. */
int ss_py_mesh_borrow_kw(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *kw);
void ss_py_mesh_release(ss_py_mesh *m);

/* A dict of a mesh's arrays, taking ownership of m's (m is left empty):
 * positions, face_start, face_verts, edge_sharpness, vertex_sharpness,
 * face_line, uvs (k, 2), corner_uvs, normals (k, 3: the file's), corner_normals (None when
 * absent).  NULL with an exception set. */
PyObject *ss_py_mesh_dict(ss_mesh *m);

/* The functions of the module, one file each. */
PyObject *ss_py_read_mesh(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_prepare_mesh(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_default_mesh(PyObject *self, PyObject *args);
PyObject *ss_py_topology(PyObject *self, PyObject *args);
PyObject *ss_py_write_mesh(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_subdivide(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_estimate(PyObject *self, PyObject *args);
PyObject *ss_py_shade(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_smoothness(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_eigen(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_render(PyObject *self, PyObject *args, PyObject *kw);
PyObject *ss_py_png_write(PyObject *self, PyObject *args);
PyObject *ss_py_png_read(PyObject *self, PyObject *args);

/* Shading options from keyword values already resolved to numbers by the
 * Python layer (scheme, boundary, levels, normals_level, weights_level,
 * average, fields, p, threads); p_vertex is borrowed into *pv (NULL when
 * None; Py_XDECREF after the call).  Returns 0 or -1 (exception set). */
int ss_py_shade_options(PyObject *kw, ss_shade_options *o, uint32_t num_vertices, PyArrayObject **pv);
#endif
