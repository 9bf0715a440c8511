/* The core library (mesh, io, rules, refinement, limit, shading) depends on
 * libc, libm and pthreads only:
 *   - this program is linked against libsubshade.a with -lm -pthread alone
 *     and runs the whole shading pipeline;
 *   - libsubshade.a references no libpng, FreeType or LAPACK symbol (nm);
 *   - libsubshade.so needs none of those libraries (ldd).
 * Build directory from $SS_BUILD (default "build"). */
#include "check.h"
#include "subshade/core.h"
#include "subshade/mesh.h"
#include "subshade/shade.h"

#include <stdio.h>

/* Names of the render and analysis dependencies, as symbols and as files. */
static const char *const foreign_symbols[] = { "png_", "FT_", "dgeev_", "dsyev_" };
static const char *const foreign_libraries[] = { "png", "freetype", "lapack", "blas", "gfortran" };

static const char *build_dir(void)
{
    const char *b = getenv("SS_BUILD");
    return b && *b ? b : "build";
}

SS_TEST(core_alone_shades_the_default_mesh)
{
    ss_mesh m = { 0 };
    ss_error err = { 0 };
    ss_shade_result r = { 0 };
    CHECK(ss_default_mesh(&m, &err) == SS_OK, "%s", err.message);
    CHECK(ss_mesh_validate(&m, NULL, NULL, &err) == SS_OK, "%s", err.message);
    CHECK(ss_shade(&m, NULL, &r, NULL, &err) == SS_OK, "%s", err.message);
    const double *nb = r.blended[SS_APPROACH_A4];
    CHECK(nb && r.num_vertices > m.num_vertices, "no n_B for %u vertices", r.num_vertices);
    for (uint32_t v = 0; nb && v < r.num_vertices; v++) {
        double len = sqrt(nb[3 * v] * nb[3 * v] + nb[3 * v + 1] * nb[3 * v + 1] + nb[3 * v + 2] * nb[3 * v + 2]);
        CHECK(fabs(len - 1) < 1e-12, "|n_B| = %.17g at vertex %u", len, v);
    }
    ss_shade_result_free(&r);
    ss_mesh_free(&m);
}

/* Runs cmd and counts its output lines containing any of names[0..n);
 * *lines gets the number of lines read, *found the first offending one. */
static int count_lines_naming(const char *cmd, const char *const *names, size_t n, int *lines, char *found,
                              size_t found_size)
{
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    char line[1024];
    int hits = 0;
    *lines = 0;
    while (fgets(line, sizeof line, p)) {
        ++*lines;
        for (size_t i = 0; i < n; i++)
            if (strstr(line, names[i])) {
                if (!hits++) snprintf(found, found_size, "%s", line);
                break;
            }
    }
    return pclose(p) == 0 ? hits : -1;
}

SS_TEST(static_core_references_no_render_or_analysis_symbol)
{
    char cmd[512], found[1024] = "";
    int lines = 0;
    snprintf(cmd, sizeof cmd, "nm -u '%s/libsubshade.a' 2>/dev/null", build_dir());
    int hits = count_lines_naming(cmd, foreign_symbols, sizeof foreign_symbols / sizeof *foreign_symbols, &lines,
                                  found, sizeof found);
    if (hits < 0) SS_SKIP("nm could not read %s/libsubshade.a", build_dir());
    CHECK(lines > 0, "nm listed no undefined symbol at all (libc's must be there)");
    CHECK(hits == 0, "%d foreign symbols, the first: %s", hits, found);
}

SS_TEST(shared_core_needs_only_libc_libm_pthreads)
{
    char cmd[512], found[1024] = "";
    int lines = 0;
    snprintf(cmd, sizeof cmd, "ldd '%s/libsubshade.so' 2>/dev/null", build_dir());
    int hits = count_lines_naming(cmd, foreign_libraries, sizeof foreign_libraries / sizeof *foreign_libraries,
                                  &lines, found, sizeof found);
    if (hits < 0) SS_SKIP("ldd could not read %s/libsubshade.so", build_dir());
    static const char *const libc[] = { "libc.so" };
    int libc_lines = 0;
    char libc_found[1024] = "";
    CHECK(count_lines_naming(cmd, libc, 1, &libc_lines, libc_found, sizeof libc_found) == 1,
          "ldd does not list libc once");
    CHECK(hits == 0, "needs %s", found);
}

int main(void)
{
    SS_RUN(core_alone_shades_the_default_mesh);
    SS_RUN(static_core_references_no_render_or_analysis_symbol);
    SS_RUN(shared_core_needs_only_libc_libm_pthreads);
    SS_TEST_EXIT();
}
