/* Helpers shared by the sub-commands (see cli.h). */
#include "cli.h"
#include "weld_cli.h"
#include "budget.h"
#include "subshade/io.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

int ss_cli_fail(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    char msg[2048];
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "subshade %s: error: ", cmd);
    ss_cli_text_string(stderr, msg);
    fputc('\n', stderr);
    return SS_EXIT_USAGE;
}

int ss_cli_report(const char *cmd, ss_result r, const ss_error *err)
{
    const char *msg = (err && err->message[0]) ? err->message : ss_result_string(r);
    fprintf(stderr, "subshade %s: error: ", cmd);
    ss_cli_text_string(stderr, msg);
    fputc('\n', stderr);
    return SS_EXIT_USAGE; /* every refusal, out of memory too */
}

int ss_cli_parse_int(const char *s, long lo, long hi, long *out)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || *end || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

int ss_cli_parse_double(const char *s, double lo, double hi, double *out)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || *end || !isfinite(v) || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

const char *ss_cli_value(const char *cmd, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        ss_cli_fail(cmd, "option %s needs a value", argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

const char *ss_cli_command = NULL;

void ss_cli_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "subshade %s: warning: ", ss_cli_command ? ss_cli_command : "");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void ss_cli_print_warnings(const ss_warnings *w)
{
    if (!w) return;
    for (size_t i = 0; i < w->count; i++) {
        fprintf(stderr, "subshade %s: warning: ", ss_cli_command ? ss_cli_command : "");
        ss_cli_text_string(stderr, w->lines[i]);
        fputc('\n', stderr);
    }
    if (w->dropped) ss_cli_warn("(%zu more warnings)", w->dropped);
}

int ss_cli_sharpness_option(const char *cmd, int argc, char **argv, int *i, ss_cli_mesh_options *o)
{
    const char *a = argv[*i], *v;
    if (!strcmp(a, "--weld")) return ss_cli_weld_option(cmd, argc, argv, i, o);
    if (!strcmp(a, "--ignore-sharpness")) {
        o->ignore_sharpness = 1;
        return 1;
    }
    if (strcmp(a, "--sharpen-angle")) return 0;
    if (!(v = ss_cli_value(cmd, argc, argv, i))) return -1;
    if (ss_cli_parse_double(v, 0.0, 180.0, &o->sharpen_degrees))
        return ss_cli_fail(cmd, "--sharpen-angle must be a number of degrees from 0 to 180 (got '%s')", v), -1;
    o->sharpen = 1;
    return 1;
}

ss_boundary ss_cli_boundary(const ss_mesh *m, int given, ss_boundary b)
{
    if (given) return b;
    if (m->boundary_request == SS_BOUNDARY_REQUEST_EDGE_ONLY) return SS_BOUNDARY_EDGE;
    if (m->boundary_request == SS_BOUNDARY_REQUEST_NONE)
        ss_cli_warn("%s:%u: 'interpolateboundary' none is not supported: boundaries are "
                    "interpolated edge and corner (choose with --boundary)",
                m->source_name ? m->source_name : "mesh", m->boundary_request_line);
    return SS_BOUNDARY_CORNER;
}

/* --sharpen-angle on a validated mesh (its level-0 topology built for it). */
static ss_result sharpen(ss_mesh *mesh, double degrees, ss_warnings *w, ss_error *err)
{
    ss_topology t = { 0 };
    ss_result r = ss_topology_build(&t, mesh, err);
    uint32_t marked = 0;
    if (r == SS_OK) r = ss_mesh_sharpen_angle(mesh, &t, degrees, &marked, err);
    if (r == SS_OK) ss_warn(w, "--sharpen-angle %g: %u edges made infinitely sharp", degrees, marked);
    ss_topology_free(&t);
    return r;
}

int ss_cli_load_mesh(const char *cmd, const char *path, const ss_cli_mesh_options *o, ss_mesh *mesh)
{
    ss_warnings warn = { 0 };
    ss_error err = { 0 };
    ss_validate_options vopts = { .fix_orientation = o ? o->fix_orientation : 0, .split_nonmanifold = 1 };
    ss_result r = ss_read_mesh_limited(path, ss_cli_budget(o ? o->max_memory : 0), mesh, &warn, &err);
    /* before validating: the non-manifold split adds sharpness of its own */
    if (r == SS_OK && o && o->ignore_sharpness) ss_mesh_drop_sharpness(mesh);
    if (r == SS_OK) r = ss_mesh_validate(mesh, &vopts, &warn, &err);
    if (r == SS_OK) r = ss_cli_weld(mesh, o, &vopts, &warn, &err);
    if (r == SS_OK && o && o->sharpen) r = sharpen(mesh, o->sharpen_degrees, &warn, &err);
    if (r == SS_OK && o && o->triangulate) {
        ss_mesh tri = { 0 };
        r = ss_mesh_triangulate(&tri, mesh, &err);
        if (r == SS_OK) {
            ss_mesh_free(mesh);
            *mesh = tri;
        }
    }
    ss_cli_print_warnings(&warn);
    ss_warnings_free(&warn);
    if (r != SS_OK) {
        ss_mesh_free(mesh);
        return ss_cli_report(cmd, r, &err);
    }
    return SS_EXIT_OK;
}

int ss_cli_check_output(const char *cmd, const char *path, const char *const *exts)
{
    const char *base = strrchr(path, '/'), *dot = strrchr(path, '.');
    base = base ? base + 1 : path;
    int ok = 0;
    for (size_t i = 0; exts[i] && !ok; i++) ok = dot && dot >= base && !strcasecmp(dot, exts[i]);
    if (!ok) {
        char list[64] = "";
        for (size_t i = 0; exts[i]; i++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? (exts[i + 1] ? ", " : " or ") : "",
                     exts[i]);
        return ss_cli_fail(cmd, "output '%s' must end in %s", path, list);
    }
    if (dot == base)
        return ss_cli_fail(cmd, "output '%s' has no name before the extension %s", path, dot);
    ss_error err = { 0 };
    if (ss_output_check(path, &err) != SS_OK) return ss_cli_report(cmd, SS_ERR_IO, &err);
    return SS_EXIT_OK;
}

unsigned long long ss_cli_physical_memory(void)
{
    long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || size <= 0) return 0;
    return (unsigned long long)pages * (unsigned long long)size;
}
