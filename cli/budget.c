/* The memory budget of a command (see budget.h). */
#include "budget.h"
#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

int ss_cli_parse_size(const char *s, uint64_t *out)
{
    if (!s || *s < '0' || *s > '9') return -1;
    double v = 0, scale = 1;
    int frac = 0;
    for (; (*s >= '0' && *s <= '9') || (*s == '.' && !frac); s++) {
        if (*s == '.') { frac = 1; continue; }
        if (frac) v += (scale /= 10) * (*s - '0');
        else v = v * 10 + (*s - '0');
    }
    static const char units[] = "KMGT";
    const char *u = *s ? strchr(units, *s >= 'a' ? *s - 32 : *s) : NULL;
    if (u) {
        for (int i = 0; i <= u - units; i++) v *= 1024.0;
        s++;
        if (*s == 'i') s++;
    }
    if (*s == 'B' || *s == 'b') s++;
    if (*s || !(v >= 1) || v >= 1.8e19) return -1;
    *out = (uint64_t)v;
    return 0;
}

/* One number from a file (0 when absent or "max"). */
static uint64_t read_number(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    unsigned long long v = 0;
    if (fscanf(f, "%llu", &v) != 1) v = 0;
    fclose(f);
    return v;
}

/* A "key value" line of a file such as memory.stat (0 when absent). */
static uint64_t read_key(const char *path, const char *key)
{
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    char k[128];
    unsigned long long v = 0, got = 0;
    while (fscanf(f, "%127s %llu", k, &v) == 2)
        if (!strcmp(k, key)) { got = v; break; }
    fclose(f);
    return got;
}

/* v1: the group's limit with its ancestors' (hierarchical_memory_limit)
 * minus its usage; the root's files when the group's path is not mounted
 * here (a container's own view). */
static uint64_t cgroup_v1_room(char *group)
{
    char path[1200];
    snprintf(path, sizeof path, "/sys/fs/cgroup/memory%s/memory.stat", group);
    uint64_t lim = read_key(path, "hierarchical_memory_limit");
    if (!lim) {
        snprintf(path, sizeof path, "/sys/fs/cgroup/memory%s/memory.limit_in_bytes", group);
        lim = read_number(path);
    }
    if (!lim) group[0] = 0, lim = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    snprintf(path, sizeof path, "/sys/fs/cgroup/memory%s/memory.usage_in_bytes", group);
    uint64_t used = read_number(path);
    if (!lim || lim >= (1ull << 60)) return UINT64_MAX;
    return lim > used ? lim - used : 0;
}

/* v2: the least room of the group and each ancestor (memory.max minus
 * memory.current), under the unified mount (/sys/fs/cgroup, or
 * /sys/fs/cgroup/unified on a hybrid system). */
static uint64_t cgroup_v2_room(char *group)
{
    static const char *const mounts[] = { "/sys/fs/cgroup", "/sys/fs/cgroup/unified" };
    uint64_t room = UINT64_MAX;
    for (int m = 0; m < 2; m++) {
        char path[1200], g[900];
        snprintf(g, sizeof g, "%s", group);
        snprintf(path, sizeof path, "%s%s/cgroup.procs", mounts[m], g);
        if (access(path, F_OK) != 0) continue;
        for (;;) {
            snprintf(path, sizeof path, "%s%s/memory.max", mounts[m], g);
            uint64_t lim = read_number(path);
            snprintf(path, sizeof path, "%s%s/memory.current", mounts[m], g);
            uint64_t used = read_number(path);
            if (lim) {
                uint64_t r = lim > used ? lim - used : 0;
                if (r < room) room = r;
            }
            char *slash = strrchr(g, '/');
            if (!slash || !g[0] || !strcmp(g, "/")) break;
            *slash = 0;
        }
        break;
    }
    return room;
}

/* What this process's memory cgroup still allows, UINT64_MAX when unlimited
 * or unknown: cgroup v2 memory.max - memory.current, or v1's
 * limit_in_bytes - usage_in_bytes, of the process's own group and the
 * groups above it. */
static uint64_t cgroup_room(void)
{
    FILE *f = fopen("/proc/self/cgroup", "r");
    if (!f) return UINT64_MAX;
    char line[1024], v2[900] = "", v1[900] = "";
    int have_v2 = 0, have_v1 = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\n")] = 0;
        if (!strncmp(line, "0::", 3)) have_v2 = snprintf(v2, sizeof v2, "%s", line + 3) >= 0;
        const char *m = strstr(line, ":memory:");
        if (m) have_v1 = snprintf(v1, sizeof v1, "%s", m + 8) >= 0;
    }
    fclose(f);
    uint64_t room = have_v1 ? cgroup_v1_room(v1) : UINT64_MAX;
    uint64_t r2 = have_v2 ? cgroup_v2_room(v2) : UINT64_MAX;
    return r2 < room ? r2 : room;
}

/* Pages this process holds: field k of /proc/self/statm, in bytes. */
static uint64_t statm_bytes(int k)
{
    FILE *f = fopen("/proc/self/statm", "r");
    if (!f) return 0;
    unsigned long long v[7] = { 0 };
    int n = fscanf(f, "%llu %llu %llu %llu %llu %llu %llu", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]);
    fclose(f);
    long page = sysconf(_SC_PAGE_SIZE);
    return n > k ? v[k] * (uint64_t)(page > 0 ? page : 4096) : 0;
}

/* What a resource limit still leaves, given what the process holds. */
static uint64_t rlimit_room(int resource, uint64_t held)
{
    struct rlimit rl;
    if (getrlimit(resource, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return UINT64_MAX;
    uint64_t lim = (uint64_t)rl.rlim_cur;
    return lim > held ? lim - held : 0;
}

uint64_t ss_cli_default_budget(void)
{
    unsigned long long phys = ss_cli_physical_memory();
    uint64_t b = phys ? phys / 2 : UINT64_MAX;
    uint64_t as = rlimit_room(RLIMIT_AS, statm_bytes(0)), data = rlimit_room(RLIMIT_DATA, statm_bytes(5));
    uint64_t cg = cgroup_room();
    /* thread stacks and libraries come out of the address space too: keep a tenth */
    if (as != UINT64_MAX) as -= as / 10;
    if (as < b) b = as;
    if (data < b) b = data;
    if (cg < b) b = cg;
    return b;
}

static int cmp_u32(const void *a, const void *b)
{
    uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    return (x > y) - (x < y);
}

/* Distinct values among n: sorted in place first (insertion sort for the
 * usual handful, qsort for a high-valence vertex). */
static size_t distinct_u32(uint32_t *a, size_t n)
{
    if (n > 16) {
        qsort(a, n, sizeof *a, cmp_u32);
    } else {
        for (size_t i = 1; i < n; i++)
            for (size_t j = i; j > 0 && a[j - 1] > a[j]; j--) {
                uint32_t t = a[j];
                a[j] = a[j - 1], a[j - 1] = t;
            }
    }
    size_t d = 0;
    for (size_t i = 0; i < n; i++) d += i == 0 || a[i] != a[i - 1];
    return d;
}

/* The control mesh's edges, counted exactly (boundaries matter: a fan of
 * triangles has half again as many edges as corners / 2), its largest
 * number of faces at a vertex and the vertices with other than `regular`
 * faces (extraordinary or on a boundary); upper bounds when they cannot be
 * counted.  Each face edge is listed under its lower end, so counting is
 * linear. */
static double edge_count(const ss_mesh *m, uint32_t regular, double *max_valence, double *irregular)
{
    size_t nc = m->face_start ? m->face_start[m->num_faces] : 0;
    uint32_t *deg = calloc((size_t)m->num_vertices + 1, sizeof *deg);
    uint32_t *start = calloc((size_t)m->num_vertices + 1, sizeof *start);
    uint32_t *other = malloc((nc ? nc : 1) * sizeof *other);
    *max_valence = (double)nc;
    *irregular = m->num_vertices;
    double n = (double)nc;
    if (deg && start && other) {
        *max_valence = 0;
        for (size_t c = 0; c < nc; c++)
            if (++deg[m->face_verts[c]] > *max_valence) *max_valence = deg[m->face_verts[c]];
        *irregular = 0;
        for (uint32_t v = 0; v < m->num_vertices; v++) *irregular += deg[v] && deg[v] != regular;
        for (uint32_t f = 0; f < m->num_faces; f++)
            for (uint32_t c = m->face_start[f], e = m->face_start[f + 1]; c < e; c++) {
                uint32_t a = m->face_verts[c], b = m->face_verts[c + 1 < e ? c + 1 : m->face_start[f]];
                start[(a < b ? a : b) + 1]++;
            }
        for (uint32_t v = 0; v < m->num_vertices; v++) start[v + 1] += start[v];
        memset(deg, 0, ((size_t)m->num_vertices + 1) * sizeof *deg); /* now the fill count */
        for (uint32_t f = 0; f < m->num_faces; f++)
            for (uint32_t c = m->face_start[f], e = m->face_start[f + 1]; c < e; c++) {
                uint32_t a = m->face_verts[c], b = m->face_verts[c + 1 < e ? c + 1 : m->face_start[f]];
                uint32_t lo = a < b ? a : b;
                other[start[lo] + deg[lo]++] = a < b ? b : a;
            }
        n = 0;
        for (uint32_t v = 0; v < m->num_vertices; v++)
            n += (double)distinct_u32(other + start[v], start[v + 1] - start[v]);
    }
    free(deg);
    free(start);
    free(other);
    return n;
}

uint64_t ss_cli_file_bytes(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode) ? (uint64_t)st.st_size : 0;
}

/* The largest sharpness tagged (a semi-sharp edge of sharpness s is sharp for
 * its first s levels only). */
static double sharpest(const ss_mesh *m)
{
    double s = 0;
    size_t nc = m->face_start ? m->face_start[m->num_faces] : 0;
    for (size_t c = 0; m->edge_sharpness && c < nc; c++)
        if (m->edge_sharpness[c] > s) s = m->edge_sharpness[c];
    for (uint32_t i = 0; m->vertex_sharpness && i < m->num_vertices; i++)
        if (m->vertex_sharpness[i] > s) s = m->vertex_sharpness[i];
    return s;
}

/* Shading every field of nv level-L vertices. */
static double shade_all_bytes(double v, double inner, int sharp, int uvs)
{
    double b = 4.9e6 + 334.0 * v + 19.8 * inner;
    if (sharp && b < 5.0e6 + 1340.0 * v) b = 5.0e6 + 1340.0 * v;
    return b + (uvs ? 120.0 * v : 0);
}

uint64_t ss_cli_estimate_bytes(const ss_mesh *m, const ss_cli_estimate *e)
{
    double v = m->num_vertices, f = m->num_faces, c = m->face_start ? m->face_start[m->num_faces] : 0;
    double kmax, irregular, ed = edge_count(m, e->scheme == SS_SCHEME_LOOP ? 6 : 4, &kmax, &irregular);
    double big = 0, inner = 0;
    /* corners of faces above quads */
    for (uint32_t i = 0; m->face_start && i < m->num_faces; i++) {
        uint32_t k = m->face_start[i + 1] - m->face_start[i];
        if (k > 4) big += k;
    }
    for (int l = 0; l < e->levels; l++) { /* counts of every level (Euler's, exact from the edges) */
        inner += v + f + c + ed;
        double nv, nf, nc, ne;
        if (e->scheme == SS_SCHEME_LOOP) nv = v + ed, nf = 4 * f, nc = 12 * f, ne = 2 * ed + 3 * f;
        else nv = v + f + ed, nf = c, nc = 4 * c, ne = 2 * ed + c;
        v = nv, f = nf, c = nc, ed = ne;
    }
    /* bytes per element of the levels below the last (topology, stencils)
     * and of the last one (positions, faces, the fields), fitted to the
     * peak memory of bench meshes, grids, a torus and extreme faces and
     * valences, then raised until none is above its estimate */
    /* sharpness tags: every level keeps its edges' sharpness, level L its rings,
       and shading keeps every level's sector tables; texture coordinates: the
       face-varying channel of every level (--limit keeps level L's rings for them) */
    const int sharp = m->edge_sharpness || m->vertex_sharpness, uvs = m->corner_uvs != NULL;
    const int sharp_at_L =
        sharp && sharpest(m) > (e->levels < SS_INFINITELY_SHARP ? e->levels : SS_INFINITELY_SHARP - 1);
    double b;
    switch (e->job) {
    case SS_JOB_SUBDIVIDE:
        b = 4.9e6 + 0.42 * (double)e->file_bytes + 35.8 * v + 33.5 * inner + (sharp_at_L ? 40.0 * v : 0) +
            (uvs ? 125.0 * v : 0);
        break;
    case SS_JOB_LIMIT:
        b = 4.9e6 + 0.42 * (double)e->file_bytes + 84.0 * v + 33.5 * inner + (sharp_at_L ? 70.0 * v : 0) +
            (uvs ? 280.0 * v : 0);
        break;
    case SS_JOB_SHADE: {
        /* the blends' bundle and its limit are written only in the support of b (near the
           irregular vertices: a band of about 512 level-L vertices per level each), and the
           pages left out are never touched when the support is small */
        double band = 512.0 * irregular * (double)(1u << (e->levels < 30 ? e->levels : 30));
        double untouched = band < v / 4 ? v - band : 0;
        b = 5.0e6 + (e->scheme == SS_SCHEME_LOOP ? 259.4 : 229.0) * v - 48.0 * untouched;
        if (sharp && b < 5.0e6 + 1120.0 * v) b = 5.0e6 + 1120.0 * v;
        b += uvs ? 80.0 * v : 0;
        /* more blends (compare's): most of the way to every field from the second on */
        if (e->approaches > 1)
            b += (shade_all_bytes(v, inner, sharp, uvs) - b) * (e->approaches > 2 ? 1.0 : 0.8);
        break;
    }
    default: b = shade_all_bytes(v, inner, sharp, uvs); break;
    }
    /* shading's per-face work on huge faces, and the limit's rings of a huge valence (the
       shading keeps such a vertex's rows and rings at every level) */
    b += (e->job == SS_JOB_SHADE ? 295.0 * big + 150.0 * e->levels * kmax : e->job > SS_JOB_SHADE ? 150.0 * big : 0) +
         100.0 * kmax;
    /* the writer's 4 MiB buffer (src/io/out_buffer.c), touched as far as the file reaches,
       comes on top of the limit's and every field's arrays (the other jobs' peaks lie before
       the write): about 40 bytes a level-L vertex, 150 with every field */
    if (e->job == SS_JOB_LIMIT || (e->writes_mesh && e->job == SS_JOB_SHADE_ALL)) {
        double out = (e->job == SS_JOB_SHADE_ALL ? 150.0 : 40.0) * v;
        b += out < 4194304.0 ? out : 4194304.0;
    }
    /* results kept besides the first: their fields and faces (a sharp mesh's
       also their corners' sectors, a textured one's their UVs) */
    const double result_extra = (sharp ? 4.0 * c + 4.0 * v : 0) + (uvs ? 16.0 * v : 0);
    b += (double)e->extra_results * (6.0 * e->result_doubles * v + 16.0 * (f + c) + result_extra);
    /* a picture is drawn after the shading's temporaries are gone: its sample buffers
     * (and the cells and sheet kept) add to what the results hold, not to the shading peak */
    if (e->image_pixels) {
        double held = 6.4e6 + (double)(1 + e->extra_results) * (6.0 * (e->result_doubles ? e->result_doubles : 7) * v +
                                                               16.0 * (f + c) + result_extra);
        double picture = (double)e->image_pixels * (32.0 + 8.0 * (e->samples > 0 ? e->samples : 4)) +
                         3.0 * (double)e->kept_pixels;
        if (held + picture > b) b = held + picture;
    }
    return b >= 1.8e19 ? UINT64_MAX : (uint64_t)b;
}

uint64_t ss_cli_budget(uint64_t explicit_budget)
{
    return explicit_budget ? explicit_budget : ss_cli_default_budget();
}

const char *ss_cli_format_bytes(uint64_t n, char *buf)
{
    if (n < 1024) snprintf(buf, 32, "%llu bytes", (unsigned long long)n);
    else if (n < (1ull << 20)) snprintf(buf, 32, "%.1f KiB", (double)n / 1024.0);
    else if (n < (1ull << 30)) snprintf(buf, 32, "%.1f MiB", (double)n / 1048576.0);
    else snprintf(buf, 32, "%.2f GiB", (double)n / 1073741824.0);
    return buf;
}

int ss_cli_check_budget(const char *cmd, const char *job, uint64_t need, uint64_t explicit_budget,
                        const char *hint)
{
    uint64_t budget = ss_cli_budget(explicit_budget);
    if (need <= budget) return SS_EXIT_OK;
    char a[32], b[32];
    return ss_cli_fail(cmd, "%s would need about %s, above the memory budget of %s (%s)%s%s", job,
                       ss_cli_format_bytes(need, a), ss_cli_format_bytes(budget, b),
                       explicit_budget ? "set with --max-memory" : "what this process may use: half the physical memory, "
                                                          "ulimit -v/-d and the cgroup's limit",
                       hint && *hint ? ": " : "", hint ? hint : "");
}
