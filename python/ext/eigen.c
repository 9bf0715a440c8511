/* eigen(): the two-ring subdivision matrix of one valence and its spectrum
 * (ss_eigen_analyze), with Theorem 1's ratio for each p. */
#include "ext.h"

#include <stdlib.h>
#include <string.h>

/* eigen(scheme, valence, p (sequence of float), method=0, rings=0). */
PyObject *ss_py_eigen(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *names[] = { "scheme", "valence", "p", "method", "rings", NULL };
    int scheme = 0, method = 0;
    unsigned int valence = 0, rings = 0;
    PyObject *p_obj;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "iIO|iI", names, &scheme, &valence, &p_obj, &method, &rings))
        return NULL;
    if (scheme < 0 || scheme > 1 || method < 0 || method > 2) return ss_py_fail("scheme or method out of range");
    PyArrayObject *pa = ss_py_in(p_obj, NPY_DOUBLE, 0, -1, "p");
    if (!pa) return NULL;
    ss_eigen_options eo = { .method = (ss_eigen_method)method, .rings = rings, .boundary = SS_BOUNDARY_CORNER };
    ss_eigen_result res = { 0 };
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_eigen_analyze(&res, (ss_scheme)scheme, valence, &eo, &err);
    Py_END_ALLOW_THREADS
    if (r != SS_OK) {
        Py_DECREF(pa);
        return ss_py_raise(r, &err);
    }
    npy_intp n = res.size, np = PyArray_SIZE(pa), sq[2] = { n, n };
    PyObject *values = PyArray_SimpleNew(1, &n, NPY_COMPLEX128), *modes = PyArray_SimpleNew(1, &n, NPY_INT32),
             *ringa = PyArray_SimpleNew(1, &n, NPY_INT32), *ratio = PyArray_SimpleNew(1, &np, NPY_DOUBLE);
    PyObject *matrix = res.matrix ? PyArray_SimpleNew(2, sq, NPY_DOUBLE) : Py_NewRef(Py_None);
    PyObject *left = res.left_dominant ? PyArray_SimpleNew(1, &n, NPY_DOUBLE) : Py_NewRef(Py_None);
    PyObject *d = NULL;
    if (values && modes && ringa && ratio && matrix && left) {
        double *v = PyArray_DATA((PyArrayObject *)values);
        int32_t *mo = PyArray_DATA((PyArrayObject *)modes), *ri = PyArray_DATA((PyArrayObject *)ringa);
        for (npy_intp i = 0; i < n; i++) {
            v[2 * i] = res.values[i].re;
            v[2 * i + 1] = res.values[i].im;
            mo[i] = res.values[i].mode;
            ri[i] = res.values[i].ring;
        }
        const double *p = PyArray_DATA(pa);
        double *ra = PyArray_DATA((PyArrayObject *)ratio);
        for (npy_intp i = 0; i < np; i++) ra[i] = ss_eigen_ratio(res.lambda, res.mu, p[i]);
        if (res.matrix) memcpy(PyArray_DATA((PyArrayObject *)matrix), res.matrix, sizeof(double) * (size_t)(n * n));
        if (res.left_dominant)
            memcpy(PyArray_DATA((PyArrayObject *)left), res.left_dominant, sizeof(double) * (size_t)n);
        d = Py_BuildValue("{sIsIsssdsIsisdsIsisdsdsOsOsOsOsOsO}", "valence", res.valence, "size", res.size,
                          "method", res.method == SS_EIGEN_FULL ? "full" : "fourier", "lambda", res.lambda,
                          "lambda_multiplicity", res.lambda_multiplicity, "lambda_mode", res.lambda_mode, "mu",
                          res.mu, "mu_multiplicity", res.mu_multiplicity, "mu_mode", res.mu_mode, "p_crit",
                          ss_eigen_p_crit(res.lambda, res.mu), "max_outside", res.max_outside, "values", values,
                          "modes", modes, "rings", ringa, "ratio", ratio, "matrix", matrix, "left_dominant", left);
    }
    Py_XDECREF(values);
    Py_XDECREF(modes);
    Py_XDECREF(ringa);
    Py_XDECREF(ratio);
    Py_XDECREF(matrix);
    Py_XDECREF(left);
    Py_DECREF(pa);
    ss_eigen_free(&res);
    return d;
}
