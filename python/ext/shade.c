/* shade() and smoothness(): ss_shade and ss_smooth_measure, their results
 * handed to numpy without copies. */
#include "ext.h"

#include <stdlib.h>
#include <string.h>

/* An int or float entry of kw (absent: the default stays). */
static int kw_int(PyObject *kw, const char *name, int *out)
{
    PyObject *v = kw ? PyDict_GetItemString(kw, name) : NULL;
    if (!v) return 0;
    long x = PyLong_AsLong(v);
    if (x == -1 && PyErr_Occurred()) return -1;
    if (x < -1000000 || x > 1000000) return ss_py_fail("%s: %ld is out of range", name, x), -1;
    *out = (int)x;
    return 0;
}

static int kw_double(PyObject *kw, const char *name, double *out)
{
    PyObject *v = kw ? PyDict_GetItemString(kw, name) : NULL;
    if (!v) return 0;
    double x = PyFloat_AsDouble(v);
    if (x == -1.0 && PyErr_Occurred()) return -1;
    *out = x;
    return 0;
}

int ss_py_shade_options(PyObject *kw, ss_shade_options *o, uint32_t num_vertices, PyArrayObject **pv)
{
    int scheme = 0, boundary = 0, average = 0, fields = 0;
    *pv = NULL;
    memset(o, 0, sizeof *o);
    if (kw_int(kw, "scheme", &scheme) || kw_int(kw, "boundary", &boundary) || kw_int(kw, "levels", &o->levels) ||
        kw_int(kw, "normals_level", &o->normals_level) || kw_int(kw, "weights_level", &o->weights_level) ||
        kw_int(kw, "average", &average) || kw_int(kw, "fields", &fields) || kw_int(kw, "threads", &o->threads) ||
        kw_double(kw, "p", &o->p))
        return -1;
    int sharp_weights = 0, uv_linear = 0, normals_from = 0;
    if (kw_int(kw, "sharp_weights", &sharp_weights) || kw_int(kw, "uv_linear", &uv_linear) ||
        kw_int(kw, "normals_from", &normals_from))
        return -1;
    if (sharp_weights < 0 || sharp_weights > SS_SHARP_WEIGHTS_ZERO || uv_linear < 0 ||
        uv_linear > SS_FVAR_LINEAR_BOUNDARIES || normals_from < 0 || normals_from > SS_NORMALS_FROM_INPUT)
        return ss_py_fail("sharp_weights, uv_linear or normals_from out of range"), -1;
    o->sharp_weights = (ss_sharp_weights)sharp_weights;
    o->uv_linear = (ss_fvar_linear)uv_linear;
    o->normals_from = (ss_normals_from)normals_from;
    if (scheme < 0 || scheme > 1 || boundary < 0 || boundary > 1 || average < 0 || average > 1)
        return ss_py_fail("scheme, boundary or average out of range"), -1;
    if (o->threads < 0 || o->threads > 64) return ss_py_fail("threads must be 0..64 (got %d)", o->threads), -1;
    o->scheme = (ss_scheme)scheme;
    o->boundary = (ss_boundary)boundary;
    o->average = (ss_shade_average)average;
    o->fields = (unsigned)fields;
    PyObject *p_vertex = kw ? PyDict_GetItemString(kw, "p_vertex") : NULL;
    *pv = ss_py_in_opt(p_vertex, NPY_DOUBLE, 0, num_vertices, "p (one value per control vertex)");
    if (PyErr_Occurred()) return -1;
    o->p_vertex = *pv ? PyArray_DATA(*pv) : NULL;
    return 0;
}

static PyObject *take3(double **p, npy_intp n)
{
    if (!*p) return Py_NewRef(Py_None);
    npy_intp dims[2] = { n, 3 };
    double *d = *p;
    *p = NULL;
    return ss_py_own(d, 2, dims, NPY_DOUBLE);
}

static PyObject *take2(double **p, const npy_intp *dims)
{
    double *d = *p;
    *p = NULL;
    return ss_py_own(d, 2, dims, NPY_DOUBLE);
}

static PyObject *take1(void **p, npy_intp n, int type)
{
    if (!*p) return Py_NewRef(Py_None);
    void *d = *p;
    *p = NULL;
    return ss_py_own(d, 1, &n, type);
}

/* Set d[key] = value, dropping the reference to value; -1 when value is NULL. */
static int put(PyObject *d, const char *key, PyObject *value)
{
    if (!value) return -1;
    int r = PyDict_SetItemString(d, key, value);
    Py_DECREF(value);
    return r;
}

/* The result as a dict of arrays (ownership moves to numpy; res is freed). */
static PyObject *shade_dict(ss_shade_result *res, const ss_warnings *w)
{
    /* the fields hold one entry per sector (num_sectors == num_vertices without sharp edges) */
    npy_intp nv = res->num_sectors ? res->num_sectors : res->num_vertices, nf1 = (npy_intp)res->num_faces + 1,
             nc = res->face_start[res->num_faces], nverts = res->num_vertices, nuv[2] = { res->num_uvs, 2 };
    int has_uv = res->uvs && res->corner_uvs;
    PyObject *d = PyDict_New(), *weight = PyList_New(SS_NUM_APPROACHES), *blended = PyList_New(SS_NUM_APPROACHES),
             *levels = PyList_New(SS_NUM_APPROACHES);
    int bad = !d || !weight || !blended || !levels;
    for (int a = 0; a < SS_NUM_APPROACHES && !bad; a++) {
        PyObject *x = take1((void **)&res->weight[a], nv, NPY_DOUBLE), *y = take3(&res->blended[a], nv);
        PyObject *z = PyLong_FromLong(res->weights_level[a]);
        bad = !x || !y || !z;
        if (x) PyList_SET_ITEM(weight, a, x);
        if (y) PyList_SET_ITEM(blended, a, y);
        if (z) PyList_SET_ITEM(levels, a, z);
    }
    bad = bad || put(d, "positions", take3(&res->positions, nverts)) ||
          put(d, "num_sectors", PyLong_FromUnsignedLong((unsigned long)nv)) ||
          put(d, "sector_vertex", take1((void **)&res->sector_vertex, nv, NPY_UINT32)) ||
          put(d, "corner_sector", take1((void **)&res->corner_sector, nc, NPY_UINT32)) ||
          put(d, "uvs", has_uv ? take2(&res->uvs, nuv) : Py_NewRef(Py_None)) ||
          put(d, "corner_uvs", has_uv ? take1((void **)&res->corner_uvs, nc, NPY_UINT32) : Py_NewRef(Py_None)) ||
          put(d, "face_parent", take1((void **)&res->face_parent, nf1 - 1, NPY_UINT32)) ||
          put(d, "face_start", take1((void **)&res->face_start, nf1, NPY_UINT32)) ||
          put(d, "face_verts", take1((void **)&res->face_verts, nc, NPY_UINT32)) ||
          put(d, "n_L", take3(&res->limit_normals, nv)) || put(d, "n_S", take3(&res->subdiv_normals, nv)) ||
          PyDict_SetItemString(d, "weight", weight) || PyDict_SetItemString(d, "blended", blended) ||
          PyDict_SetItemString(d, "weights_level", levels) ||
          put(d, "scheme", PyLong_FromLong(res->scheme)) || put(d, "boundary", PyLong_FromLong(res->boundary)) ||
          put(d, "levels", PyLong_FromLong(res->levels)) ||
          put(d, "normals_level", PyLong_FromLong(res->normals_level)) || put(d, "p", PyFloat_FromDouble(res->p)) ||
          put(d, "num_extraordinary", PyLong_FromUnsignedLong(res->num_extraordinary)) ||
          put(d, "num_degenerate", PyLong_FromUnsignedLong(res->num_degenerate)) ||
          put(d, "num_cancelled", PyLong_FromUnsignedLong(res->num_cancelled)) ||
          put(d, "warnings", ss_py_warnings(w));
    ss_shade_result_free(res);
    Py_XDECREF(weight);
    Py_XDECREF(blended);
    Py_XDECREF(levels);
    if (bad) Py_CLEAR(d);
    return d;
}

/* shade(positions, face_start, face_verts, **options) with the options of
 * ss_py_shade_options. */
PyObject *ss_py_shade(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    PyObject *pos, *fs, *fv;
    if (!PyArg_ParseTuple(args, "OOO", &pos, &fs, &fv)) return NULL;
    ss_py_mesh pm;
    if (ss_py_mesh_borrow_kw(&pm, pos, fs, fv, kw) < 0) return NULL;
    ss_shade_options o;
    PyArrayObject *pv = NULL;
    if (ss_py_shade_options(kw, &o, pm.mesh.num_vertices, &pv) < 0) {
        Py_XDECREF(pv);
        ss_py_mesh_release(&pm);
        return NULL;
    }
    ss_shade_result res = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_shade(&pm.mesh, &o, &res, &w, &err);
    Py_END_ALLOW_THREADS
    Py_XDECREF(pv);
    ss_py_mesh_release(&pm);
    PyObject *d = r == SS_OK ? shade_dict(&res, &w) : ss_py_raise(r, &err);
    ss_warnings_free(&w);
    return d;
}

/* One point of a smoothness measurement as a dict of arrays over fields x levels. */
static PyObject *smooth_point(const ss_smooth_result *res, const ss_smooth_point *pt)
{
    npy_intp nl = res->to - res->from + 1, dims[2] = { SS_SMOOTH_NUM_FIELDS, nl }, nf = SS_SMOOTH_NUM_FIELDS;
    PyObject *deriv = PyArray_SimpleNew(2, dims, NPY_DOUBLE), *growth = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    PyObject *flags[4], *vals[2];
    for (int i = 0; i < 4; i++) flags[i] = PyArray_SimpleNew(1, &nf, NPY_BOOL);
    for (int i = 0; i < 2; i++) vals[i] = PyArray_SimpleNew(1, &nf, NPY_DOUBLE);
    PyObject *d = NULL;
    int ok = deriv && growth;
    for (int i = 0; i < 4; i++) ok = ok && flags[i];
    for (int i = 0; i < 2; i++) ok = ok && vals[i];
    if (ok) {
        double *dd = PyArray_DATA((PyArrayObject *)deriv), *gg = PyArray_DATA((PyArrayObject *)growth);
        npy_bool *f[4];
        double *v[2];
        for (int i = 0; i < 4; i++) f[i] = PyArray_DATA((PyArrayObject *)flags[i]);
        for (int i = 0; i < 2; i++) v[i] = PyArray_DATA((PyArrayObject *)vals[i]);
        for (int k = 0; k < SS_SMOOTH_NUM_FIELDS; k++) {
            for (npy_intp l = 0; l < nl; l++) {
                dd[k * nl + l] = pt->deriv[k][l];
                gg[k * nl + l] = pt->growth[k][l];
            }
            f[0][k] = pt->not_c1[k] != 0;
            f[1][k] = pt->rising[k] != 0;
            f[2][k] = pt->falling[k] != 0;
            f[3][k] = pt->other_eigenvalue[k] != 0;
            v[0][k] = pt->implied[k];
            v[1][k] = pt->nearest[k];
        }
        d = Py_BuildValue("{sIsIsOsdsdsdsOsOsOsOsOsOsO}", "vertex", pt->vertex, "valence", pt->valence, "boundary",
                          pt->boundary ? Py_True : Py_False, "lambda", pt->lambda, "mu", pt->mu, "expected",
                          pt->expected, "deriv", deriv, "growth", growth, "not_c1", flags[0], "rising", flags[1],
                          "falling", flags[2], "other_eigenvalue", flags[3], "implied", vals[0], "nearest", vals[1]);
    }
    Py_XDECREF(deriv);
    Py_XDECREF(growth);
    for (int i = 0; i < 4; i++) Py_XDECREF(flags[i]);
    for (int i = 0; i < 2; i++) Py_XDECREF(vals[i]);
    return d;
}

/* smoothness(positions, face_start, face_verts, from_level, to_level, tol,
 * max_faces, max_bytes, **shade options). */
PyObject *ss_py_smoothness(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    PyObject *pos, *fs, *fv;
    int from = 0, to = 0;
    double tol = 0;
    unsigned long long max_faces = 0, max_bytes = 0;
    if (!PyArg_ParseTuple(args, "OOOiidKK", &pos, &fs, &fv, &from, &to, &tol, &max_faces, &max_bytes)) return NULL;
    ss_py_mesh pm;
    if (ss_py_mesh_borrow(&pm, pos, fs, fv, Py_None, Py_None) < 0) return NULL;
    ss_smooth_options so;
    memset(&so, 0, sizeof so);
    PyArrayObject *pv = NULL;
    if (ss_py_shade_options(kw, &so.shade, pm.mesh.num_vertices, &pv) < 0) {
        Py_XDECREF(pv);
        ss_py_mesh_release(&pm);
        return NULL;
    }
    so.from = from;
    so.to = to;
    so.tol = tol;
    so.max_faces = max_faces;
    so.max_bytes = max_bytes;
    ss_smooth_result res = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_smooth_measure(&pm.mesh, &so, &res, &w, &err);
    Py_END_ALLOW_THREADS
    Py_XDECREF(pv);
    ss_py_mesh_release(&pm);
    if (r != SS_OK) {
        ss_warnings_free(&w);
        return ss_py_raise(r, &err);
    }
    PyObject *points = PyList_New(0), *have = PyList_New(0), *d = NULL;
    int bad = !points || !have;
    for (uint32_t i = 0; i < res.num_points && !bad; i++) {
        PyObject *p = smooth_point(&res, &res.points[i]);
        bad = !p || PyList_Append(points, p) < 0;
        Py_XDECREF(p);
    }
    for (int k = 0; k < SS_SMOOTH_NUM_FIELDS && !bad; k++) {
        PyObject *s = PyUnicode_FromString(ss_smooth_field_name((ss_smooth_field)k));
        PyObject *t = s ? Py_BuildValue("(Oi)", s, res.have[k] != 0) : NULL;
        bad = !t || PyList_Append(have, t) < 0;
        Py_XDECREF(s);
        Py_XDECREF(t);
    }
    PyObject *warnings = bad ? NULL : ss_py_warnings(&w);
    if (warnings)
        d = Py_BuildValue("{sisisdsisOsOsO}", "from", res.from, "to", res.to, "tol", res.tol, "scheme", res.scheme,
                          "fields", have, "points", points, "warnings", warnings);
    Py_XDECREF(warnings);
    Py_XDECREF(points);
    Py_XDECREF(have);
    ss_smooth_free(&res);
    ss_warnings_free(&w);
    return d;
}
