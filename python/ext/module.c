/* The _subshade module: its table of functions, subshade.Error, and the
 * conversions between numpy arrays and the library's plain arrays. */
#define SS_PY_MODULE_MAIN
#include "ext.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

PyObject *ss_py_error;

#define SS_PY_RESULT_NAME(name, msg) #name,
static const char *const result_names[] = { SS_RESULT_LIST(SS_PY_RESULT_NAME) };
#undef SS_PY_RESULT_NAME

static PyObject *raise_with_code(const char *message, const char *code)
{
    PyObject *exc = PyObject_CallFunction(ss_py_error, "s", message);
    if (!exc) return NULL;
    PyObject *c = PyUnicode_FromString(code);
    if (c) {
        PyObject_SetAttrString(exc, "code", c);
        Py_DECREF(c);
    }
    PyErr_SetObject(ss_py_error, exc);
    Py_DECREF(exc);
    return NULL;
}

PyObject *ss_py_raise(ss_result r, const ss_error *err)
{
    const char *msg = err && err->message[0] ? err->message : ss_result_string(r);
    if (r == SS_ERR_NOMEM && !(err && err->message[0])) return PyErr_NoMemory();
    return raise_with_code(msg, (unsigned)r < SS_RESULT_COUNT ? result_names[r] : "?");
}

PyObject *ss_py_fail(const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return raise_with_code(buf, result_names[SS_ERR_ARG]);
}

static void free_buffer(PyObject *cap) { free(PyCapsule_GetPointer(cap, "subshade.buffer")); }

PyObject *ss_py_own(void *data, int nd, const npy_intp *dims, int type)
{
    if (!data) return PyArray_ZEROS(nd, (npy_intp *)dims, type, 0);
    PyObject *a = PyArray_SimpleNewFromData(nd, (npy_intp *)dims, type, data);
    if (!a) {
        free(data);
        return NULL;
    }
    PyObject *cap = PyCapsule_New(data, "subshade.buffer", free_buffer);
    if (!cap) {
        Py_DECREF(a);
        free(data);
        return NULL;
    }
    if (PyArray_SetBaseObject((PyArrayObject *)a, cap) < 0) { /* steals cap, which frees data */
        Py_DECREF(a);
        return NULL;
    }
    return a;
}

PyArrayObject *ss_py_in(PyObject *obj, int type, npy_intp cols, npy_intp n, const char *name)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROM_OTF(obj, type, NPY_ARRAY_IN_ARRAY);
    if (!a) {
        PyErr_Clear();
        ss_py_fail("%s: cannot be read as an array of %s", name,
                   type == NPY_DOUBLE ? "float64" : type == NPY_UINT32 ? "uint32" : "numbers");
        return NULL;
    }
    npy_intp size = PyArray_SIZE(a);
    int nd = PyArray_NDIM(a);
    if (cols > 0) {
        int ok = nd == 2 ? PyArray_DIM(a, 1) == cols : nd == 1 && size % cols == 0;
        if (!ok) {
            Py_DECREF(a);
            ss_py_fail("%s: expected shape (n, %ld)", name, (long)cols);
            return NULL;
        }
    } else if (nd != 1) {
        Py_DECREF(a);
        ss_py_fail("%s: expected a one-dimensional array, got %d dimensions", name, nd);
        return NULL;
    }
    npy_intp rows = cols > 0 ? size / cols : size;
    if (n >= 0 && rows != n) {
        Py_DECREF(a);
        ss_py_fail("%s: expected %ld rows, got %ld", name, (long)n, (long)rows);
        return NULL;
    }
    if (rows > (npy_intp)SS_MAX_INDEX) {
        Py_DECREF(a);
        ss_py_fail("%s: %ld rows are more than the library's limit %u", name, (long)rows, SS_MAX_INDEX);
        return NULL;
    }
    return a;
}

PyArrayObject *ss_py_in_opt(PyObject *obj, int type, npy_intp cols, npy_intp n, const char *name)
{
    if (!obj || obj == Py_None) return NULL;
    return ss_py_in(obj, type, cols, n, name);
}

PyObject *ss_py_warnings(const ss_warnings *w)
{
    PyObject *list = PyList_New(0);
    if (!list) return NULL;
    for (size_t i = 0; w && i < w->count + (w->dropped > 0); i++) {
        PyObject *s = i < w->count ? PyUnicode_DecodeUTF8(w->lines[i], (Py_ssize_t)strlen(w->lines[i]), "replace")
                                   : PyUnicode_FromFormat("(%zu more warnings)", w->dropped);
        if (!s || PyList_Append(list, s) < 0) {
            Py_XDECREF(s);
            Py_DECREF(list);
            return NULL;
        }
        Py_DECREF(s);
    }
    return list;
}

void ss_py_mesh_release(ss_py_mesh *m)
{
    Py_XDECREF(m->positions);
    Py_XDECREF(m->face_start);
    Py_XDECREF(m->face_verts);
    Py_XDECREF(m->edge_sharpness);
    Py_XDECREF(m->vertex_sharpness);
    Py_XDECREF(m->uvs);
    Py_XDECREF(m->corner_uvs);
    Py_XDECREF(m->normals);
    Py_XDECREF(m->corner_normals);
    memset(m, 0, sizeof *m);
}

/* Corner-indexed data: values (k, cols) with one index per corner, each below k; both or neither. */
static int borrow_corner_data(PyObject *kw, const char *vname, const char *cname, npy_intp cols, npy_intp nc,
                              PyArrayObject **values, PyArrayObject **corner)
{
    PyObject *v = kw ? PyDict_GetItemString(kw, vname) : NULL, *c = kw ? PyDict_GetItemString(kw, cname) : NULL;
    if (!v) v = Py_None;
    if (!c) c = Py_None;
    if ((v == Py_None) != (c == Py_None)) return ss_py_fail("%s and %s go together", vname, cname), -1;
    if (v == Py_None) return 0;
    if (!(*values = ss_py_in(v, NPY_DOUBLE, cols, -1, vname))) return -1;
    if (!(*corner = ss_py_in(c, NPY_UINT32, 0, nc, cname))) return -1;
    npy_intp k = PyArray_SIZE(*values) / cols;
    const uint32_t *idx = PyArray_DATA(*corner);
    for (npy_intp i = 0; i < nc; i++)
        if (idx[i] >= k) return ss_py_fail("%s: corner %ld names value %u of %ld", cname, (long)i, idx[i], (long)k), -1;
    return 0;
}

static int borrow(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *es, PyObject *vs, PyObject *kw);

int ss_py_mesh_borrow(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *es, PyObject *vs)
{
    return borrow(m, pos, fs, fv, es, vs, NULL);
}

int ss_py_mesh_borrow_kw(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *kw)
{
    PyObject *es = kw ? PyDict_GetItemString(kw, "edge_sharpness") : NULL;
    PyObject *vs = kw ? PyDict_GetItemString(kw, "vertex_sharpness") : NULL;
    return borrow(m, pos, fs, fv, es ? es : Py_None, vs ? vs : Py_None, kw);
}

static int borrow(ss_py_mesh *m, PyObject *pos, PyObject *fs, PyObject *fv, PyObject *es, PyObject *vs, PyObject *kw)
{
    memset(m, 0, sizeof *m);
    if (!(m->positions = ss_py_in(pos, NPY_DOUBLE, 3, -1, "vertices"))) goto fail;
    if (!(m->face_start = ss_py_in(fs, NPY_UINT32, 0, -1, "face offsets"))) goto fail;
    npy_intp nf1 = PyArray_SIZE(m->face_start);
    const uint32_t *start = PyArray_DATA(m->face_start);
    if (nf1 < 1 || start[0] != 0) {
        ss_py_fail("face offsets: expected F + 1 offsets starting at 0");
        goto fail;
    }
    if (!(m->face_verts = ss_py_in(fv, NPY_UINT32, 0, -1, "face indices"))) goto fail;
    npy_intp nc = PyArray_SIZE(m->face_verts);
    for (npy_intp f = 0; f + 1 < nf1; f++)
        if (start[f + 1] < start[f] || start[f + 1] > nc) {
            ss_py_fail("face offsets: offset %ld (%u) is below the one before or past the %ld face indices",
                       (long)(f + 1), start[f + 1], (long)nc);
            goto fail;
        }
    if (start[nf1 - 1] != nc) {
        ss_py_fail("face offsets: the last offset (%u) must equal the number of face indices (%ld)",
                   start[nf1 - 1], (long)nc);
        goto fail;
    }
    m->edge_sharpness = ss_py_in_opt(es, NPY_FLOAT32, 0, nc, "edge sharpness");
    if (PyErr_Occurred()) goto fail;
    npy_intp nv = PyArray_SIZE(m->positions) / 3;
    m->vertex_sharpness = ss_py_in_opt(vs, NPY_FLOAT32, 0, nv, "vertex sharpness");
    if (PyErr_Occurred()) goto fail;
    m->mesh.num_vertices = (uint32_t)nv;
    m->mesh.num_faces = (uint32_t)(nf1 - 1);
    m->mesh.positions = PyArray_DATA(m->positions);
    m->mesh.face_start = PyArray_DATA(m->face_start);
    m->mesh.face_verts = PyArray_DATA(m->face_verts);
    m->mesh.edge_sharpness = m->edge_sharpness ? PyArray_DATA(m->edge_sharpness) : NULL;
    m->mesh.vertex_sharpness = m->vertex_sharpness ? PyArray_DATA(m->vertex_sharpness) : NULL;
    if (borrow_corner_data(kw, "uvs", "corner_uvs", 2, nc, &m->uvs, &m->corner_uvs) ||
        borrow_corner_data(kw, "input_normals", "corner_normals", 3, nc, &m->normals, &m->corner_normals))
        goto fail;
    if (m->uvs) {
        m->mesh.num_uvs = (uint32_t)(PyArray_SIZE(m->uvs) / 2);
        m->mesh.uvs = PyArray_DATA(m->uvs);
        m->mesh.corner_uvs = PyArray_DATA(m->corner_uvs);
    }
    if (m->normals) {
        m->mesh.num_normals = (uint32_t)(PyArray_SIZE(m->normals) / 3);
        m->mesh.normals = PyArray_DATA(m->normals);
        m->mesh.corner_normals = PyArray_DATA(m->corner_normals);
    }
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_mesh_validate(&m->mesh, NULL, NULL, &err);
    Py_END_ALLOW_THREADS
    if (r != SS_OK) {
        ss_py_raise(r, &err);
        goto fail;
    }
    return 0;
fail:
    ss_py_mesh_release(m);
    return -1;
}

static PyObject *take(void **p, npy_intp n, int type)
{
    void *data = *p;
    *p = NULL;
    return ss_py_own(data, 1, &n, type);
}

PyObject *ss_py_mesh_dict(ss_mesh *m)
{
    npy_intp nv = m->num_vertices, nf = m->num_faces, nc = m->face_start ? m->face_start[nf] : 0;
    npy_intp dims[2] = { nv, 3 };
    int has_es = m->edge_sharpness != NULL, has_vs = m->vertex_sharpness != NULL, has_fl = m->face_line != NULL;
    PyObject *pos = ss_py_own(m->positions, 2, dims, NPY_DOUBLE);
    m->positions = NULL;
    PyObject *fs = take((void **)&m->face_start, nf + 1, NPY_UINT32);
    PyObject *fv = take((void **)&m->face_verts, nc, NPY_UINT32);
    PyObject *es = has_es ? take((void **)&m->edge_sharpness, nc, NPY_FLOAT32) : Py_NewRef(Py_None);
    PyObject *vs = has_vs ? take((void **)&m->vertex_sharpness, nv, NPY_FLOAT32) : Py_NewRef(Py_None);
    PyObject *fl = has_fl ? take((void **)&m->face_line, nf, NPY_UINT32) : Py_NewRef(Py_None);
    int has_uv = m->uvs && m->corner_uvs, has_n = m->normals && m->corner_normals;
    npy_intp duv[2] = { m->num_uvs, 2 }, dn[2] = { m->num_normals, 3 };
    PyObject *uv = has_uv ? ss_py_own(m->uvs, 2, duv, NPY_DOUBLE) : Py_NewRef(Py_None);
    if (has_uv) m->uvs = NULL;
    PyObject *cuv = has_uv ? take((void **)&m->corner_uvs, nc, NPY_UINT32) : Py_NewRef(Py_None);
    PyObject *nrm = has_n ? ss_py_own(m->normals, 2, dn, NPY_DOUBLE) : Py_NewRef(Py_None);
    if (has_n) m->normals = NULL;
    PyObject *cn = has_n ? take((void **)&m->corner_normals, nc, NPY_UINT32) : Py_NewRef(Py_None);
    ss_mesh_free(m);
    PyObject *d = NULL;
    if (pos && fs && fv && es && vs && fl && uv && cuv && nrm && cn)
        d = Py_BuildValue("{sOsOsOsOsOsOsOsOsOsO}", "positions", pos, "face_start", fs, "face_verts", fv,
                          "edge_sharpness", es, "vertex_sharpness", vs, "face_line", fl, "uvs", uv, "corner_uvs", cuv,
                          "normals", nrm, "corner_normals", cn);
    Py_XDECREF(uv);
    Py_XDECREF(cuv);
    Py_XDECREF(nrm);
    Py_XDECREF(cn);
    Py_XDECREF(pos);
    Py_XDECREF(fs);
    Py_XDECREF(fv);
    Py_XDECREF(es);
    Py_XDECREF(vs);
    Py_XDECREF(fl);
    return d;
}

#define KW METH_VARARGS | METH_KEYWORDS
static PyMethodDef methods[] = {
    { "read_mesh", (PyCFunction)(void (*)(void))ss_py_read_mesh, KW, "read_mesh(path, fix_orientation, triangulate)" },
    { "prepare_mesh", (PyCFunction)(void (*)(void))ss_py_prepare_mesh, KW, "validate (and repair) mesh arrays" },
    { "default_mesh", ss_py_default_mesh, METH_NOARGS, "the built-in default mesh" },
    { "topology", ss_py_topology, METH_VARARGS, "edges, valences and flags of a mesh" },
    { "write_mesh", (PyCFunction)(void (*)(void))ss_py_write_mesh, KW, "write OBJ or PLY" },
    { "subdivide", (PyCFunction)(void (*)(void))ss_py_subdivide, KW, "uniform refinement, optionally to the limit" },
    { "estimate", ss_py_estimate, METH_VARARGS, "the refiner's memory estimate in bytes" },
    { "shade", (PyCFunction)(void (*)(void))ss_py_shade, KW, "the shading pipeline (ss_shade)" },
    { "smoothness", (PyCFunction)(void (*)(void))ss_py_smoothness, KW, "ss_smooth_measure" },
    { "eigen", (PyCFunction)(void (*)(void))ss_py_eigen, KW, "ss_eigen_analyze for one valence" },
    { "render", (PyCFunction)(void (*)(void))ss_py_render, KW, "ss_render of a scene" },
    { "png_write", ss_py_png_write, METH_VARARGS, "png_write(image, path)" },
    { "png_read", ss_py_png_read, METH_VARARGS, "png_read(path) -> (h, w, 3) uint8" },
    { NULL, NULL, 0, NULL }
};

static struct PyModuleDef module = {
    PyModuleDef_HEAD_INIT, "_subshade",
    "The C half of the subshade package: thin wrappers over libsubshade's public API.  Use the "
    "subshade package instead.", -1, methods, NULL, NULL, NULL, NULL
};

PyMODINIT_FUNC PyInit__subshade(void)
{
    import_array();
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    ss_py_error = PyErr_NewExceptionWithDoc(
        "subshade.Error",
        "A failure reported by the subshade library: the message is the library's and names the "
        "place (file:line, face, edge, vertex or option); .code is the result's name "
        "(SS_ERR_PARSE, SS_ERR_TOPOLOGY, SS_ERR_ARG, ...).",
        PyExc_ValueError, NULL);
    if (!ss_py_error || PyModule_AddObjectRef(m, "Error", ss_py_error) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    PyModule_AddIntConstant(m, "MAX_LEVEL", SS_MAX_LEVEL);
    PyModule_AddIntConstant(m, "FIELD_NL", SS_FIELD_NL);
    PyModule_AddIntConstant(m, "FIELD_NS", SS_FIELD_NS);
    PyModule_AddIntConstant(m, "FIELD_A1", SS_FIELD_A1);
    PyModule_AddIntConstant(m, "SHADE_NO_REFINEMENT", SS_SHADE_NO_REFINEMENT);
    PyModule_AddIntConstant(m, "SHADE_LEVEL_AUTO", SS_SHADE_LEVEL_AUTO);
    return m;
}
