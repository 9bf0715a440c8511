/* subdivide(): uniform refinement and, on request, the limit surface, and
 * the memory estimate shade() checks first.  The only file of the extension
 * that calls refine.h and limit.h: refine_to_limit() below does all the
 * refining and limit evaluation. */
#include "ext.h"

#include <stdlib.h>
#include <string.h>

/* What refine_to_limit hands back: malloc'd arrays the caller owns. */
typedef struct subdivided {
    uint32_t num_vertices, num_faces;
    uint32_t *face_start, *face_verts; /* level L's faces */
    double *positions;                 /* 3 * num_vertices: refined, or limit positions */
    double *normals;                   /* 3 * num_vertices limit normals (limit only), else NULL */
    uint32_t num_degenerate;           /* zero limit normals */
} subdivided;

/* Refine m (validated) uniformly ro->levels times and, with limit, move the
 * level-L points to the limit surface with the limit normals: exactly what
 * `subshade subdivide [--limit]` computes.  Refuses jobs estimated above
 * max_bytes (0: no bound).  Runs without the GIL. */
static ss_result refine_to_limit(const ss_mesh *m, const ss_refine_options *ro, int limit, uint64_t max_bytes,
                                 subdivided *out, ss_error *err)
{
    memset(out, 0, sizeof *out);
    uint64_t need = ss_refine_estimate_bytes(m, ro);
    if (max_bytes && need > max_bytes)
        return ss_error_set(err, SS_ERR_LIMIT,
                            "refining %u faces %d times would need about %.1f MiB, above the memory budget of "
                            "%.1f MiB (raise max_memory, or use fewer levels)",
                            m->num_faces, ro->levels, (double)need / 1048576.0, (double)max_bytes / 1048576.0);
    ss_refiner ref = { 0 };
    double *pos = NULL;
    ss_result r = ss_refiner_build(&ref, m, ro, err);
    if (r == SS_OK) r = ss_refine_data(&ref, 0, ref.levels, m->positions, 3, &pos, err);
    ss_topology *top = r == SS_OK ? &ref.level[ref.levels] : NULL;
    if (r == SS_OK && limit) {
        size_t n3 = (size_t)top->num_vertices * 3;
        out->positions = ss_alloc_array(n3 + 1, sizeof(double));
        out->normals = ss_alloc_array(n3 + 1, sizeof(double));
        if (!out->positions || !out->normals) r = ss_error_set(err, SS_ERR_NOMEM, "out of memory for the limit surface");
        else {
            ss_limit_desc ld = { .points = pos, .position = out->positions, .normal = out->normals,
                                 .num_degenerate = &out->num_degenerate, .threads = ro->threads };
            r = ss_limit_eval(&ref, &ld, err);
        }
        free(pos);
    } else {
        out->positions = pos;
    }
    if (r == SS_OK) {
        /* The level-L faces are the refiner's heap arrays: taken over, not copied. */
        out->num_vertices = top->num_vertices;
        out->num_faces = top->num_faces;
        out->face_start = top->face_start;
        out->face_verts = top->face_verts;
        top->face_start = top->face_verts = NULL;
    } else {
        free(out->positions);
        free(out->normals);
        memset(out, 0, sizeof *out);
    }
    ss_refiner_free(&ref);
    return r;
}

PyObject *ss_py_subdivide(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *names[] = { "positions", "face_start", "face_verts", "scheme", "boundary", "levels", "limit",
                             "threads", "max_memory", "edge_sharpness", "vertex_sharpness", NULL };
    PyObject *pos, *fs, *fv, *es = Py_None, *vs = Py_None;
    int scheme = 0, boundary = 0, levels = 2, limit = 0, threads = 0;
    unsigned long long max_memory = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOO|iiipiKOO", names, &pos, &fs, &fv, &scheme, &boundary, &levels,
                                     &limit, &threads, &max_memory, &es, &vs))
        return NULL;
    if (scheme < 0 || scheme > 1 || boundary < 0 || boundary > 1) return ss_py_fail("scheme or boundary out of range");
    if (levels < 0 || levels > SS_MAX_LEVEL)
        return ss_py_fail("levels must be a whole number from 0 to %d (got %d)", SS_MAX_LEVEL, levels);
    if (threads < 0 || threads > 64) return ss_py_fail("threads must be 0..64 (got %d)", threads);
    ss_py_mesh pm;
    if (ss_py_mesh_borrow(&pm, pos, fs, fv, es, vs) < 0) return NULL; /* sharpness applies as in the command */
    ss_refine_options ro = { 0 };
    ro.scheme = (ss_scheme)scheme;
    ro.boundary = (ss_boundary)boundary;
    ro.levels = levels;
    ro.threads = threads;
    ro.faces_only_last_level = 1; /* as the command: faces are all the result needs of level L */
    subdivided s;
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = refine_to_limit(&pm.mesh, &ro, limit, max_memory, &s, &err);
    Py_END_ALLOW_THREADS
    ss_py_mesh_release(&pm);
    if (r != SS_OK) return ss_py_raise(r, &err);
    npy_intp dims[2] = { s.num_vertices, 3 }, nf1 = (npy_intp)s.num_faces + 1, nc = s.face_start[s.num_faces];
    PyObject *p = ss_py_own(s.positions, 2, dims, NPY_DOUBLE);
    PyObject *n = s.normals ? ss_py_own(s.normals, 2, dims, NPY_DOUBLE) : Py_NewRef(Py_None);
    PyObject *a = ss_py_own(s.face_start, 1, &nf1, NPY_UINT32);
    PyObject *b = ss_py_own(s.face_verts, 1, &nc, NPY_UINT32);
    PyObject *d = NULL;
    if (p && n && a && b)
        d = Py_BuildValue("{sOsOsOsOsI}", "positions", p, "normals", n, "face_start", a, "face_verts", b,
                          "num_degenerate", s.num_degenerate);
    Py_XDECREF(p);
    Py_XDECREF(n);
    Py_XDECREF(a);
    Py_XDECREF(b);
    return d;
}

/* estimate(positions, face_start, face_verts, scheme, boundary, levels) -> the
 * refiner's estimate in bytes of refining the mesh (ss_refine_estimate_bytes). */
PyObject *ss_py_estimate(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *pos, *fs, *fv;
    int scheme, boundary, levels;
    if (!PyArg_ParseTuple(args, "OOOiii", &pos, &fs, &fv, &scheme, &boundary, &levels)) return NULL;
    if (scheme < 0 || scheme > 1 || boundary < 0 || boundary > 1 || levels < 0 || levels > SS_MAX_LEVEL)
        return ss_py_fail("scheme, boundary or levels out of range");
    ss_py_mesh pm;
    if (ss_py_mesh_borrow(&pm, pos, fs, fv, Py_None, Py_None) < 0) return NULL;
    ss_refine_options ro = { 0 };
    ro.scheme = (ss_scheme)scheme;
    ro.boundary = (ss_boundary)boundary;
    ro.levels = levels;
    ro.faces_only_last_level = 1;
    ro.keep_last_stencils = 1; /* as the commands' shading estimate */
    uint64_t need = ss_refine_estimate_bytes(&pm.mesh, &ro);
    ss_py_mesh_release(&pm);
    return PyLong_FromUnsignedLongLong(need);
}
