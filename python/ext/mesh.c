/* Meshes in and out: reading, validating and repairing, the default mesh,
 * topology for Mesh.info(), and writing OBJ / PLY. */
#include "ext.h"

#include <stdlib.h>
#include <string.h>

/* Validate (with the repairs asked for) a mesh we own, then hand its arrays
 * to Python with the warnings. */
static PyObject *finish_mesh(ss_mesh *m, int fix_orientation, int triangulate, ss_warnings *w)
{
    ss_error err = { 0 };
    ss_validate_options vo = { .fix_orientation = fix_orientation };
    ss_result r;
    ss_mesh tri = { 0 };
    Py_BEGIN_ALLOW_THREADS
    r = ss_mesh_validate(m, &vo, w, &err);
    if (r == SS_OK && triangulate && (r = ss_mesh_triangulate(&tri, m, &err)) == SS_OK) {
        ss_mesh_free(m);
        *m = tri;
    }
    Py_END_ALLOW_THREADS
    if (r != SS_OK) {
        ss_mesh_free(m);
        return ss_py_raise(r, &err);
    }
    PyObject *warnings = ss_py_warnings(w);
    PyObject *d = warnings ? ss_py_mesh_dict(m) : NULL;
    ss_mesh_free(m);
    if (d && PyDict_SetItemString(d, "warnings", warnings) < 0) Py_CLEAR(d);
    Py_XDECREF(warnings);
    return d;
}

PyObject *ss_py_read_mesh(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *names[] = { "path", "fix_orientation", "triangulate", NULL };
    PyObject *path_obj;
    int fix = 0, tri = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|pp", names, PyUnicode_FSConverter, &path_obj, &fix, &tri))
        return NULL;
    ss_mesh m = { 0 };
    ss_warnings w = { 0 };
    ss_error err = { 0 };
    ss_result r;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    r = ss_read_mesh(path, &m, &w, &err);
    Py_END_ALLOW_THREADS
    Py_DECREF(path_obj);
    PyObject *d = r == SS_OK ? finish_mesh(&m, fix, tri, &w) : ss_py_raise(r, &err);
    ss_warnings_free(&w);
    return d;
}

PyObject *ss_py_prepare_mesh(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *names[] = { "positions", "face_start", "face_verts", "edge_sharpness", "vertex_sharpness",
                             "fix_orientation", "triangulate", NULL };
    PyObject *pos, *fs, *fv, *es = Py_None, *vs = Py_None;
    int fix = 0, tri = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "OOO|OOpp", names, &pos, &fs, &fv, &es, &vs, &fix, &tri))
        return NULL;
    /* Check the arrays' shapes and indices as borrowed ones are, without validating ... */
    PyArrayObject *a_pos = ss_py_in(pos, NPY_DOUBLE, 3, -1, "vertices");
    PyArrayObject *a_fs = a_pos ? ss_py_in(fs, NPY_UINT32, 0, -1, "face offsets") : NULL;
    PyArrayObject *a_fv = a_fs ? ss_py_in(fv, NPY_UINT32, 0, -1, "face indices") : NULL;
    PyObject *d = NULL;
    if (!a_fv) goto done;
    npy_intp nv = PyArray_SIZE(a_pos) / 3, nf1 = PyArray_SIZE(a_fs), nc = PyArray_SIZE(a_fv);
    const uint32_t *start = PyArray_DATA(a_fs);
    if (nf1 < 1 || start[0] != 0 || start[nf1 - 1] != nc) {
        ss_py_fail("face offsets: expected F + 1 offsets from 0 to the number of face indices (%ld)", (long)nc);
        goto done;
    }
    for (npy_intp f = 0; f + 1 < nf1; f++)
        if (start[f + 1] < start[f]) {
            ss_py_fail("face offsets: offset %ld (%u) is below the one before (%u)", (long)(f + 1), start[f + 1],
                       start[f]);
            goto done;
        }
    PyArrayObject *a_es = ss_py_in_opt(es, NPY_FLOAT32, 0, nc, "edge sharpness");
    if (PyErr_Occurred()) goto done;
    PyArrayObject *a_vs = ss_py_in_opt(vs, NPY_FLOAT32, 0, nv, "vertex sharpness");
    if (PyErr_Occurred()) {
        Py_XDECREF(a_es);
        goto done;
    }
    /* ... then copy them into a mesh of our own: validation may flip faces. */
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_result r = ss_mesh_alloc(&m, (uint32_t)nv, (uint32_t)(nf1 - 1), (uint32_t)nc, &err);
    if (r == SS_OK && a_es && !(m.edge_sharpness = malloc(sizeof(float) * (size_t)(nc ? nc : 1)))) r = SS_ERR_NOMEM;
    if (r == SS_OK && a_vs && !(m.vertex_sharpness = malloc(sizeof(float) * (size_t)(nv ? nv : 1)))) r = SS_ERR_NOMEM;
    if (r != SS_OK) {
        ss_mesh_free(&m);
        ss_py_raise(r, &err);
    } else {
        memcpy(m.positions, PyArray_DATA(a_pos), sizeof(double) * 3 * (size_t)nv);
        memcpy(m.face_start, start, sizeof(uint32_t) * (size_t)nf1);
        memcpy(m.face_verts, PyArray_DATA(a_fv), sizeof(uint32_t) * (size_t)nc);
        if (a_es) memcpy(m.edge_sharpness, PyArray_DATA(a_es), sizeof(float) * (size_t)nc);
        if (a_vs) memcpy(m.vertex_sharpness, PyArray_DATA(a_vs), sizeof(float) * (size_t)nv);
        ss_warnings w = { 0 };
        d = finish_mesh(&m, fix, tri, &w);
        ss_warnings_free(&w);
    }
    Py_XDECREF(a_es);
    Py_XDECREF(a_vs);
done:
    Py_XDECREF(a_pos);
    Py_XDECREF(a_fs);
    Py_XDECREF(a_fv);
    return d;
}

PyObject *ss_py_default_mesh(PyObject *self, PyObject *args)
{
    (void)self;
    (void)args;
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_result r = ss_default_mesh(&m, &err);
    if (r != SS_OK) return ss_py_raise(r, &err);
    ss_warnings w = { 0 };
    PyObject *d = finish_mesh(&m, 0, 0, &w);
    ss_warnings_free(&w);
    return d;
}

static uint32_t uf_find(uint32_t *parent, uint32_t x)
{
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
}

/* Connected components of the used vertices joined by the edges (or of the
 * boundary vertices joined by the boundary edges: the boundary loops). */
static uint32_t count_components(const ss_topology *t, int boundary_only, uint32_t *parent)
{
    for (uint32_t v = 0; v < t->num_vertices; v++) parent[v] = v;
    for (uint32_t e = 0; e < t->num_edges; e++) {
        if (boundary_only && t->edge_faces[2 * e] != SS_NONE && t->edge_faces[2 * e + 1] != SS_NONE) continue;
        uint32_t a = uf_find(parent, t->edge_verts[2 * e]), b = uf_find(parent, t->edge_verts[2 * e + 1]);
        if (a != b) parent[a < b ? b : a] = a < b ? a : b;
    }
    uint32_t n = 0;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        int counted = boundary_only ? (t->vert_flags[v] & SS_VFLAG_BOUNDARY) != 0 : !(t->vert_flags[v] & SS_VFLAG_UNUSED);
        n += counted && uf_find(parent, v) == v;
    }
    return n;
}

/* topology(positions, face_start, face_verts) -> dict: edges (E, 2),
 * valence, boundary, corner, unused, extraordinary_catmark, extraordinary_loop
 * (bool per vertex), components, boundary_loops and boundary_edges (counts). */
PyObject *ss_py_topology(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *pos, *fs, *fv;
    if (!PyArg_ParseTuple(args, "OOO", &pos, &fs, &fv)) return NULL;
    ss_py_mesh pm;
    if (ss_py_mesh_borrow(&pm, pos, fs, fv, Py_None, Py_None) < 0) return NULL;
    ss_topology t = { 0 };
    ss_error err = { 0 };
    ss_result r;
    Py_BEGIN_ALLOW_THREADS
    r = ss_topology_build(&t, &pm.mesh, &err);
    Py_END_ALLOW_THREADS
    ss_py_mesh_release(&pm);
    if (r != SS_OK) return ss_py_raise(r, &err);
    npy_intp nv = t.num_vertices, ne[2] = { t.num_edges, 2 };
    PyObject *edges = PyArray_SimpleNew(2, ne, NPY_UINT32);
    PyObject *flags[6] = { 0 };
    for (int i = 0; i < 6; i++) flags[i] = PyArray_SimpleNew(1, &nv, i == 0 ? NPY_UINT32 : NPY_BOOL);
    PyObject *d = NULL;
    int ok = edges != NULL;
    for (int i = 0; i < 6; i++) ok = ok && flags[i];
    if (ok) {
        memcpy(PyArray_DATA((PyArrayObject *)edges), t.edge_verts, sizeof(uint32_t) * 2 * (size_t)t.num_edges);
        uint32_t *val = PyArray_DATA((PyArrayObject *)flags[0]);
        npy_bool *b[5];
        for (int i = 0; i < 5; i++) b[i] = PyArray_DATA((PyArrayObject *)flags[i + 1]);
        for (uint32_t v = 0; v < t.num_vertices; v++) {
            val[v] = ss_valence(&t, v);
            b[0][v] = (t.vert_flags[v] & SS_VFLAG_BOUNDARY) != 0;
            b[1][v] = (t.vert_flags[v] & SS_VFLAG_CORNER) != 0;
            b[2][v] = (t.vert_flags[v] & SS_VFLAG_UNUSED) != 0;
        }
        for (int s = 0; s < 2; s++) {
            ss_topology_mark_extraordinary(&t, s ? SS_SCHEME_LOOP : SS_SCHEME_CATMARK);
            for (uint32_t v = 0; v < t.num_vertices; v++)
                b[3 + s][v] = (t.vert_flags[v] & SS_VFLAG_EXTRAORDINARY) && !(t.vert_flags[v] & SS_VFLAG_UNUSED);
        }
        uint32_t *parent = malloc(sizeof *parent * ((size_t)t.num_vertices + 1));
        if (!parent) {
            PyErr_NoMemory();
        } else {
            uint32_t comps = count_components(&t, 0, parent), loops = count_components(&t, 1, parent), nb = 0;
            free(parent);
            for (uint32_t e = 0; e < t.num_edges; e++)
                nb += t.edge_faces[2 * e] == SS_NONE || t.edge_faces[2 * e + 1] == SS_NONE;
            d = Py_BuildValue("{sOsOsOsOsOsOsOsIsIsI}", "edges", edges, "valence", flags[0], "boundary", flags[1],
                              "corner", flags[2], "unused", flags[3], "extraordinary_catmark", flags[4],
                              "extraordinary_loop", flags[5], "components", comps, "boundary_loops", loops,
                              "boundary_edges", nb);
        }
    }
    Py_XDECREF(edges);
    for (int i = 0; i < 6; i++) Py_XDECREF(flags[i]);
    ss_topology_free(&t);
    return d;
}

/* write_mesh(path, positions, face_start, face_verts, normals=None,
 * properties={} (name -> float64 array of n), ascii=False, double=False). */
PyObject *ss_py_write_mesh(PyObject *self, PyObject *args, PyObject *kw)
{
    (void)self;
    static char *names[] = { "path", "positions", "face_start", "face_verts", "normals", "properties", "ascii",
                             "double", "corner_normals", "uvs", "corner_uvs", NULL };
    PyObject *path_obj, *pos, *fs, *fv, *nrm = Py_None, *props = Py_None, *cn = Py_None, *uv = Py_None,
                                                 *cuv = Py_None;
    int ascii = 0, dbl = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&OOO|OOppOOO", names, PyUnicode_FSConverter, &path_obj, &pos, &fs,
                                     &fv, &nrm, &props, &ascii, &dbl, &cn, &uv, &cuv))
        return NULL;
    PyArrayObject *a_cn = NULL, *a_uv = NULL, *a_cuv = NULL;
    PyObject *result = NULL;
    ss_py_mesh pm;
    enum { MAX_PROPS = 64 };
    PyArrayObject *parr[MAX_PROPS] = { 0 };
    ss_vertex_property pdesc[MAX_PROPS];
    size_t np = 0;
    PyArrayObject *a_nrm = NULL;
    if (ss_py_mesh_borrow(&pm, pos, fs, fv, Py_None, Py_None) < 0) goto done_path;
    npy_intp nv = pm.mesh.num_vertices, nc = pm.mesh.face_start[pm.mesh.num_faces];
    /* with corner_normals, normals (and the properties) have one row per entry corners name */
    a_cn = ss_py_in_opt(cn, NPY_UINT32, 0, nc, "corner_normals");
    if (PyErr_Occurred()) goto done;
    a_nrm = ss_py_in_opt(nrm, NPY_DOUBLE, 3, a_cn ? -1 : nv, "normals");
    if (PyErr_Occurred()) goto done;
    if (a_cn && !a_nrm) {
        ss_py_fail("corner_normals needs normals");
        goto done;
    }
    if (a_cn) nv = PyArray_SIZE(a_nrm) / 3;
    a_uv = ss_py_in_opt(uv, NPY_DOUBLE, 2, -1, "uvs");
    if (PyErr_Occurred()) goto done;
    a_cuv = ss_py_in_opt(cuv, NPY_UINT32, 0, nc, "corner_uvs");
    if (PyErr_Occurred()) goto done;
    if (!a_uv != !a_cuv) {
        ss_py_fail("uvs and corner_uvs go together");
        goto done;
    }
    if (props != Py_None) {
        if (!PyDict_Check(props)) {
            ss_py_fail("properties: expected a dict of name -> array of one value per vertex");
            goto done;
        }
        PyObject *key, *value;
        Py_ssize_t pos_i = 0;
        while (PyDict_Next(props, &pos_i, &key, &value)) {
            if (np == MAX_PROPS) {
                ss_py_fail("properties: at most %d", MAX_PROPS);
                goto done;
            }
            const char *name = PyUnicode_Check(key) ? PyUnicode_AsUTF8(key) : NULL;
            if (!name) {
                PyErr_Clear();
                ss_py_fail("properties: names must be str");
                goto done;
            }
            if (!(parr[np] = ss_py_in(value, NPY_DOUBLE, 0, nv, name))) goto done;
            pdesc[np].name = name;
            pdesc[np].data = PyArray_DATA(parr[np]);
            pdesc[np].data_f32 = NULL;
            pdesc[np].stride = 1;
            np++;
        }
    }
    ss_write_mesh wm = ss_write_mesh_of(&pm.mesh);
    wm.normals = a_nrm ? PyArray_DATA(a_nrm) : NULL;
    if (a_cn) { /* the writers check every index */
        wm.num_normals = (uint32_t)nv;
        wm.corner_normals = PyArray_DATA(a_cn);
        wm.num_normal_properties = np;
        wm.normal_properties = np ? pdesc : NULL;
    } else {
        wm.num_properties = np;
        wm.properties = np ? pdesc : NULL;
    }
    if (a_uv) {
        wm.num_uvs = (uint32_t)(PyArray_SIZE(a_uv) / 2);
        wm.uvs = PyArray_DATA(a_uv);
        wm.corner_uvs = PyArray_DATA(a_cuv);
    }
    ss_write_options wo = { .ascii = ascii, .double_precision = dbl };
    ss_error err = { 0 };
    ss_result r;
    const char *path = PyBytes_AS_STRING(path_obj);
    Py_BEGIN_ALLOW_THREADS
    r = ss_write_mesh_file(path, &wm, &wo, &err);
    Py_END_ALLOW_THREADS
    result = r == SS_OK ? Py_NewRef(Py_None) : ss_py_raise(r, &err);
done:
    for (size_t i = 0; i < np; i++) Py_XDECREF(parr[i]);
    Py_XDECREF(a_nrm);
    Py_XDECREF(a_cn);
    Py_XDECREF(a_uv);
    Py_XDECREF(a_cuv);
    ss_py_mesh_release(&pm);
done_path:
    Py_DECREF(path_obj);
    return result;
}
