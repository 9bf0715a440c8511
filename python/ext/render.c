/* render(), png_write(), png_read(): ss_render of a scene made of numpy
 * arrays, and PNG files through the library. */
#include "ext.h"

#include <stdlib.h>
#include <string.h>

/* Read `count` floats of kw[name] (a number when count is 1) into out;
 * absent or None leaves out as it is.  *given is set when present. */
static int kw_doubles(PyObject *kw, const char *name, double *out, int count, int *given)
{
    PyObject *v = kw ? PyDict_GetItemString(kw, name) : NULL;
    if (given) *given = 0;
    if (!v || v == Py_None) return 0;
    if (count == 1) {
        double x = PyFloat_AsDouble(v);
        if (x == -1.0 && PyErr_Occurred()) return -1;
        *out = x;
    } else {
        PyObject *seq = PySequence_Fast(v, name);
        if (!seq) return -1;
        if (PySequence_Fast_GET_SIZE(seq) != count) {
            Py_DECREF(seq);
            return ss_py_fail("%s: expected %d numbers", name, count), -1;
        }
        for (int i = 0; i < count; i++) {
            out[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
            if (out[i] == -1.0 && PyErr_Occurred()) {
                Py_DECREF(seq);
                return -1;
            }
        }
        Py_DECREF(seq);
    }
    if (given) *given = 1;
    return 0;
}

static int kw_uint(PyObject *kw, const char *name, uint32_t *out)
{
    double x = *out;
    if (kw_doubles(kw, name, &x, 1, NULL)) return -1;
    if (!(x >= 0 && x <= 4294967295.0) || x != (double)(uint32_t)x)
        return ss_py_fail("%s: expected a whole number >= 0 (got %g)", name, x), -1;
    *out = (uint32_t)x;
    return 0;
}

static int render_options(PyObject *kw, ss_render_options *o, const char **colorbar_title)
{
    memset(o, 0, sizeof *o);
    double view[2] = { 0, 0 }, range[2] = { 0, 0 };
    int view_given = 0;
    uint32_t u_mode = 0, ortho = 0, no_colorbar = 0;
    if (kw_uint(kw, "width", &o->width) || kw_uint(kw, "height", &o->height) || kw_uint(kw, "samples", &o->samples) ||
        kw_uint(kw, "mode", &u_mode) || kw_uint(kw, "threads", &o->threads) || kw_uint(kw, "ortho", &ortho) ||
        kw_uint(kw, "stripes", &o->stripes) || kw_uint(kw, "no_colorbar", &no_colorbar) ||
        kw_doubles(kw, "view", view, 2, &view_given) || kw_doubles(kw, "zoom", &o->zoom, 1, NULL) ||
        kw_doubles(kw, "fov", &o->fov_deg, 1, NULL) || kw_doubles(kw, "color", o->color, 3, NULL) ||
        kw_doubles(kw, "background", o->background, 3, NULL) ||
        kw_doubles(kw, "light_dir", o->light_dir, 3, NULL) || kw_doubles(kw, "stripe_dir", o->stripe_dir, 3, NULL) ||
        kw_doubles(kw, "scalar_range", range, 2, NULL) || kw_doubles(kw, "wire_width", &o->wire_width, 1, NULL) ||
        kw_doubles(kw, "wire_color", o->wire_color, 3, NULL) ||
        kw_doubles(kw, "mark_radius", &o->mark_radius, 1, NULL))
        return -1;
    o->mode = (ss_render_mode)u_mode;
    o->ortho = ortho != 0;
    o->no_colorbar = no_colorbar != 0;
    o->view_given = view_given;
    o->view_az_deg = view[0];
    o->view_el_deg = view[1];
    o->scalar_min = range[0];
    o->scalar_max = range[1];
    PyObject *t = kw ? PyDict_GetItemString(kw, "colorbar_title") : NULL;
    if (t && t != Py_None) {
        if (!(*colorbar_title = PyUnicode_AsUTF8(t))) return -1;
        o->colorbar_title = *colorbar_title;
    }
    return 0;
}

/* render(positions, face_start, face_verts, normals, normals2, scalars,
 * wire_edges, wire_vertices, mark_points, mark_labels, **options) -> (h, w, 3) uint8. */
PyObject *ss_py_render(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    PyObject *o[10];
    if (!PyArg_ParseTuple(args, "OOOOOOOOOO", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5], &o[6], &o[7], &o[8], &o[9]))
        return NULL;
    PyArrayObject *a[10] = { 0 };
    const char **labels = NULL;
    PyObject *result = NULL, *label_seq = NULL;
    ss_scene sc;
    memset(&sc, 0, sizeof sc);
    if (!(a[0] = ss_py_in(o[0], NPY_DOUBLE, 3, -1, "positions"))) goto done;
    npy_intp nv = PyArray_SIZE(a[0]) / 3;
    if (!(a[1] = ss_py_in(o[1], NPY_UINT32, 0, -1, "face offsets"))) goto done;
    if (PyArray_SIZE(a[1]) < 1) {
        ss_py_fail("face offsets: expected F + 1 offsets");
        goto done;
    }
    if (!(a[2] = ss_py_in(o[2], NPY_UINT32, 0, -1, "face indices"))) goto done;
    const uint32_t *fs = PyArray_DATA(a[1]);
    npy_intp nf = PyArray_SIZE(a[1]) - 1;
    if (fs[0] != 0 || fs[nf] != PyArray_SIZE(a[2])) {
        ss_py_fail("face offsets: must run from 0 to the number of face indices");
        goto done;
    }
    for (npy_intp f = 0; f < nf; f++)
        if (fs[f + 1] < fs[f]) {
            ss_py_fail("face offsets: offset %ld is below the one before", (long)(f + 1));
            goto done;
        }
    /* corner_normals (keyword): the fields hold one entry per sector, corner c using entry
       corner_normals[c] (split normals across sharp edges) */
    PyObject *cn = kw ? PyDict_GetItemString(kw, "corner_normals") : NULL;
    npy_intp nn = nv, nc = PyArray_SIZE(a[2]);
    if (cn && cn != Py_None) {
        if (!(a[9] = ss_py_in(cn, NPY_UINT32, 0, nc, "corner normals"))) goto done;
        if (!(a[3] = ss_py_in(o[3], NPY_DOUBLE, 3, -1, "normals"))) goto done;
        nn = PyArray_SIZE(a[3]) / 3;
        const uint32_t *idx = PyArray_DATA(a[9]);
        for (npy_intp c = 0; c < nc; c++)
            if (idx[c] >= nn) {
                ss_py_fail("corner normals: corner %ld names entry %u of %ld", (long)c, idx[c], (long)nn);
                goto done;
            }
    } else a[3] = ss_py_in_opt(o[3], NPY_DOUBLE, 3, nv, "normals");
    if (!PyErr_Occurred()) a[4] = ss_py_in_opt(o[4], NPY_DOUBLE, 3, nn, "second normals");
    if (!PyErr_Occurred()) a[5] = ss_py_in_opt(o[5], NPY_DOUBLE, 0, nn, "scalars");
    if (!PyErr_Occurred()) a[6] = ss_py_in_opt(o[6], NPY_UINT32, 2, -1, "wire edges");
    if (!PyErr_Occurred()) a[7] = ss_py_in_opt(o[7], NPY_DOUBLE, 3, -1, "wire vertices");
    if (!PyErr_Occurred()) a[8] = ss_py_in_opt(o[8], NPY_DOUBLE, 3, -1, "mark points");
    if (PyErr_Occurred()) goto done;
    sc.num_vertices = (uint32_t)nv;
    sc.positions = PyArray_DATA(a[0]);
    sc.num_faces = (uint32_t)nf;
    sc.face_start = fs;
    sc.face_verts = PyArray_DATA(a[2]);
    sc.normals = a[3] ? PyArray_DATA(a[3]) : NULL;
    sc.normals2 = a[4] ? PyArray_DATA(a[4]) : NULL;
    sc.scalars = a[5] ? PyArray_DATA(a[5]) : NULL;
    if (a[9]) {
        sc.num_normals = (uint32_t)nn;
        sc.corner_normals = PyArray_DATA(a[9]);
    }
    if (a[6]) {
        sc.num_wire_edges = (uint32_t)(PyArray_SIZE(a[6]) / 2);
        sc.wire_edges = PyArray_DATA(a[6]);
        const uint32_t *we = sc.wire_edges;
        npy_intp wv = a[7] ? PyArray_SIZE(a[7]) / 3 : nv;
        for (npy_intp i = 0; i < PyArray_SIZE(a[6]); i++)
            if (we[i] >= wv) {
                ss_py_fail("wire edges: index %u of edge %ld is past the %ld wire vertices", we[i], (long)(i / 2),
                           (long)wv);
                goto done;
            }
        if (a[7]) {
            sc.num_wire_vertices = (uint32_t)wv;
            sc.wire_vertices = PyArray_DATA(a[7]);
        }
    }
    if (a[8]) {
        sc.num_marks = (uint32_t)(PyArray_SIZE(a[8]) / 3);
        sc.mark_points = PyArray_DATA(a[8]);
        if (o[9] != Py_None) {
            if (!(label_seq = PySequence_Fast(o[9], "mark labels: expected a sequence of str"))) goto done;
            if (PySequence_Fast_GET_SIZE(label_seq) != (Py_ssize_t)sc.num_marks) {
                ss_py_fail("mark labels: expected one per mark point (%u)", sc.num_marks);
                goto done;
            }
            if (!(labels = calloc(sc.num_marks + 1, sizeof *labels))) {
                PyErr_NoMemory();
                goto done;
            }
            for (uint32_t i = 0; i < sc.num_marks; i++) {
                PyObject *s = PySequence_Fast_GET_ITEM(label_seq, i);
                if (s != Py_None && !(labels[i] = PyUnicode_AsUTF8(s))) goto done;
            }
            sc.mark_labels = labels;
        }
    }
    ss_render_options ro;
    const char *title = NULL;
    if (render_options(kw, &ro, &title) < 0) goto done;
    ss_image img = { 0 };
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_render(&sc, &ro, &img, &err);
    Py_END_ALLOW_THREADS
    if (r != SS_OK) {
        ss_py_raise(r, &err);
        goto done;
    }
    npy_intp dims[3] = { img.height, img.width, 3 };
    result = ss_py_own(img.rgb, 3, dims, NPY_UINT8); /* the image's pixels, not copied */
done:
    for (int i = 0; i < 10; i++) Py_XDECREF(a[i]);
    Py_XDECREF(label_seq);
    free(labels);
    return result;
}

/* The pixels of an (h, w, 3) uint8 array as a borrowed ss_image. */
static PyArrayObject *image_in(PyObject *obj, ss_image *img)
{
    PyArrayObject *a = (PyArrayObject *)PyArray_FROM_OTF(obj, NPY_UINT8, NPY_ARRAY_IN_ARRAY);
    if (!a) return NULL;
    if (PyArray_NDIM(a) != 3 || PyArray_DIM(a, 2) != 3 || PyArray_DIM(a, 0) < 1 || PyArray_DIM(a, 1) < 1 ||
        PyArray_DIM(a, 0) > SS_IMAGE_MAX_SIZE || PyArray_DIM(a, 1) > SS_IMAGE_MAX_SIZE) {
        Py_DECREF(a);
        ss_py_fail("image: expected an (h, w, 3) uint8 array with sides 1..%u", SS_IMAGE_MAX_SIZE);
        return NULL;
    }
    img->height = (uint32_t)PyArray_DIM(a, 0);
    img->width = (uint32_t)PyArray_DIM(a, 1);
    img->rgb = PyArray_DATA(a);
    return a;
}

PyObject *ss_py_png_write(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *obj, *path_obj;
    if (!PyArg_ParseTuple(args, "OO&", &obj, PyUnicode_FSConverter, &path_obj)) return NULL;
    ss_image img;
    PyArrayObject *a = image_in(obj, &img);
    PyObject *result = NULL;
    if (a) {
        ss_error err = { 0 };
        ss_result r;
        const char *path = PyBytes_AS_STRING(path_obj);
        Py_BEGIN_ALLOW_THREADS
        r = ss_png_write(&img, path, &err);
        Py_END_ALLOW_THREADS
        result = r == SS_OK ? Py_NewRef(Py_None) : ss_py_raise(r, &err);
        Py_DECREF(a);
    }
    Py_DECREF(path_obj);
    return result;
}

PyObject *ss_py_png_read(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *path_obj;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path_obj)) return NULL;
    ss_image img = { 0 };
    ss_error err = { 0 };
    ss_result r;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    r = ss_png_read(&img, path, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path_obj);
    if (r != SS_OK) return ss_py_raise(r, &err);
    npy_intp dims[3] = { img.height, img.width, 3 };
    return ss_py_own(img.rgb, 3, dims, NPY_UINT8);
}
