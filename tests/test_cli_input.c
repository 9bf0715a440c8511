/* Odd inputs get messages that say what is wrong and where: other formats
 * named, UTF-16 and NUL bytes recognised, reading held to the budget,
 * every error naming the file (binary PLY too) with one prefix, JSON and
 * terminal output escaped, p-file rules matching --p, long number words
 * read, and closed meshes wound inward reported and turned outward. */
#include "check.h"
#include "cli_run.h"

#include <signal.h>
#include <stdint.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static const char *dir;
static char cube[600];

static int contains(const char *s, const char *sub) { return strstr(s, sub) != NULL; }

static const char *write_bytes(const char *name, const void *data, size_t n)
{
    static char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f) fwrite(data, 1, n, f), fclose(f);
    return path;
}

static int info(cli_result *r, const char *path, const char *opts)
{
    char args[1400];
    snprintf(args, sizeof args, "info '%s' %s", path, opts);
    return cli_run(r, args);
}

SS_TEST(other_formats_are_named)
{
    cli_result r;
    static const struct { const char *name, *text, *says; } cases[] = {
        { "a.stl", "solid part\n facet normal 0 0 1\n  outer loop\n", "ASCII STL" },
        { "a.gltf", "{\n \"asset\": {\"version\": \"2.0\"}, \"meshes\": []\n}\n", "glTF" },
        { "a.glb", "glTF\x02\x00\x00\x00", "GLB" },
        { "a.dae", "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"x\">\n", "COLLADA" },
        { "a.obj.gz", "\x1f\x8b\x08\x00", "gzip" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *p = write_bytes(cases[i].name, cases[i].text, strlen(cases[i].text));
        CHECK(info(&r, p, "") == 2 && contains(r.err, cases[i].says) && contains(r.err, cases[i].name) &&
                  contains(r.err, "not read"),
              "%s: %d %s", cases[i].name, r.status, r.err);
        CHECK(!contains(r.err, "empty mesh"), "%s read as an empty mesh", cases[i].name);
    }
    unsigned char stl[84 + 50] = { 0 };
    stl[80] = 1;
    const char *p = write_bytes("b.stl", stl, sizeof stl);
    CHECK(info(&r, p, "") == 2 && contains(r.err, "binary STL"), "binary STL: %s", r.err);
}

SS_TEST(utf16_is_recognised)
{
    cli_result r;
    const char text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    unsigned char le[2 + 2 * sizeof text], be[2 * sizeof text];
    le[0] = 0xFF, le[1] = 0xFE;
    for (size_t i = 0; i < sizeof text - 1; i++) {
        le[2 + 2 * i] = (unsigned char)text[i], le[3 + 2 * i] = 0;
        be[2 * i] = 0, be[2 * i + 1] = (unsigned char)text[i];
    }
    const char *p = write_bytes("u16le.obj", le, 2 + 2 * (sizeof text - 1));
    CHECK(info(&r, p, "") == 2 && contains(r.err, "UTF-16") && contains(r.err, "u16le.obj"), "with BOM: %s", r.err);
    p = write_bytes("u16be.obj", be, 2 * (sizeof text - 1));
    CHECK(info(&r, p, "") == 2 && contains(r.err, "UTF-16"), "without BOM: %s", r.err);
}

SS_TEST(nul_bytes_are_refused_with_their_line)
{
    cli_result r;
    const char text[] = "v 0 0 0\nv 1 0 0\0garbage\nv 0 1 0\nf 1 2 3\n";
    const char *p = write_bytes("nul.obj", text, sizeof text - 1);
    CHECK(info(&r, p, "") == 2 && contains(r.err, "nul.obj:2") && contains(r.err, "NUL"), "%s", r.err);
    time_t t0 = time(NULL);
    CHECK(info(&r, "/dev/zero", "") == 2 && contains(r.err, "/dev/zero:1") && contains(r.err, "NUL"), "/dev/zero: %d %s",
          r.status, r.err);
    CHECK(time(NULL) - t0 <= 2, "/dev/zero took %ld s", (long)(time(NULL) - t0));
}

SS_TEST(reading_is_held_to_the_budget)
{
    cli_result r;
    /* a FIFO fed text forever: refused once the budget has arrived */
    char fifo[600];
    snprintf(fifo, sizeof fifo, "%s/endless.obj", dir);
    CHECK(mkfifo(fifo, 0600) == 0, "mkfifo");
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGPIPE, SIG_DFL);
        FILE *f = fopen(fifo, "w");
        for (;;) fputs("v 0 0 0\n", f);
    }
    time_t t0 = time(NULL);
    CHECK(info(&r, fifo, "--max-memory 8M") == 2 && contains(r.err, "endless.obj") && contains(r.err, "budget"),
          "%d %s", r.status, r.err);
    CHECK(time(NULL) - t0 <= 5, "took %ld s", (long)(time(NULL) - t0));
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    remove(fifo);
    /* a regular file above the budget: refused before reading */
    CHECK(info(&r, cube, "--max-memory 100") == 2 && contains(r.err, "above the memory budget"), "%s", r.err);
}

SS_TEST(every_error_names_the_file_with_one_prefix)
{
    cli_result r;
    /* binary PLY: face 1 refers to vertex 5 of 3 */
    static const char head[] = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\nelement face 2\n"
                               "property list uchar int vertex_indices\nend_header\n";
    unsigned char buf[sizeof head + 36 + 26];
    memcpy(buf, head, sizeof head - 1);
    size_t n = sizeof head - 1;
    float xyz[9] = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
    memcpy(buf + n, xyz, 36), n += 36;
    int32_t f0[3] = { 0, 1, 2 }, f1[3] = { 0, 2, 5 };
    buf[n++] = 3, memcpy(buf + n, f0, 12), n += 12;
    buf[n++] = 3, memcpy(buf + n, f1, 12), n += 12;
    const char *p = write_bytes("bad.ply", buf, n);
    CHECK(info(&r, p, "") == 2 && contains(r.err, "subshade info: error: ") && contains(r.err, "bad.ply") &&
              contains(r.err, "face 1"),
          "binary PLY: %s", r.err);
    /* a non-manifold refusal names the file and the vertex too (a fin's line with a semi-sharp edge) */
    p = cli_write_file(dir, "nm.obj",
                       "v 0 0 0\nv 0 1 0\nv 0 2 0\nv 1 0 0\nv 1 1 0\nv 1 2 0\nv -0.5 0 0.8\nv -0.5 1 0.8\n"
                       "v -0.5 2 0.8\nv -0.5 0 -0.8\nv -0.5 1 -0.8\nv -0.5 2 -0.8\nf 1 4 5 2\nf 2 5 6 3\nf 1 7 8 2\n"
                       "f 2 8 9 3\nf 1 10 11 2\nf 2 11 12 3\nt crease 2/1/0 1 4 0.5\n");
    CHECK(info(&r, p, "") == 2 && contains(r.err, "nm.obj: vertex 1:"), "%s", r.err);
    /* usage errors and p-file errors carry the same prefix */
    char args[1400];
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p-file '%s'", cube, dir, dir);
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "subshade shade: error: ") && contains(r.err, "is a directory"),
          "p-file directory: %s", r.err);
    CHECK(cli_run(&r, "subdivide --levels 99") == 2 && contains(r.err, "subshade subdivide: error: "), "%s", r.err);
}

SS_TEST(output_is_escaped)
{
    cli_result r;
    const char text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nzz\x1b[31mred\xff\x01\nf 1 2 3\n";
    const char *p = write_bytes("esc\x1b[1m\xfe.obj", text, sizeof text - 1);
    CHECK(info(&r, p, "--json") == 0, "%s", r.err);
    CHECK(!strchr(r.out, 0x1b) && !strchr(r.out, '\xff') && !strchr(r.out, '\xfe') && !strchr(r.out, 0x01),
          "raw bytes in the JSON: %s", r.out);
    CHECK(contains(r.out, "\\u001b[31mred\\ufffd\\u0001") && contains(r.out, "esc\\u001b[1m\\ufffd.obj"),
          "escapes: %s", r.out);
    CHECK(info(&r, p, "") == 0, "%s", r.err);
    CHECK(!strchr(r.out, 0x1b) && !strchr(r.out, '\xff') && !strchr(r.err, 0x1b), "raw escape in the text: %s",
          r.out);
    CHECK(contains(r.out, "zz\\x1b[31mred\\xff\\x01") && contains(r.out, "mesh: "), "text escapes: %s", r.out);
    remove(p);
}

SS_TEST(p_file_follows_the_rules_of_p)
{
    cli_result r;
    char args[1400];
    const char *p = cli_write_file(dir, "bom.txt", "\xef\xbb\xbf" "0 2\n1 0.5\n");
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p-file '%s'", cube, dir, p);
    CHECK(cli_run(&r, args) == 0, "a byte-order mark: %s", r.err);
    static const char nul[] = "0 2\n1 3\0 junk\n";
    p = write_bytes("nul.txt", nul, sizeof nul - 1);
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p-file '%s'", cube, dir, p);
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "nul.txt:2") && contains(r.err, "NUL"), "NUL: %s", r.err);
    p = cli_write_file(dir, "big.txt", "0 1e301\n");
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p-file '%s'", cube, dir, p);
    CHECK(cli_run(&r, args) == 2 && contains(r.err, "big.txt:1"), "1e301 in the p-file: %s", r.err);
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p 1e301", cube, dir);
    CHECK(cli_run(&r, args) == 2, "--p 1e301: %s", r.err);
    p = cli_write_file(dir, "edge.txt", "0 1e300\n");
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p-file '%s'", cube, dir, p);
    int a = cli_run(&r, args);
    snprintf(args, sizeof args, "shade '%s' -o '%s/x.ply' --levels 1 --p 1e300", cube, dir);
    CHECK(a == 0 && cli_run(&r, args) == 0, "1e300 accepted by one and not the other: %s", r.err);
}

SS_TEST(long_number_words_are_read)
{
    cli_result r;
    char text[2000];
    int n = snprintf(text, sizeof text, "v 0.");
    for (int i = 0; i < 300; i++) text[n++] = '0';
    n += snprintf(text + n, sizeof text - (size_t)n, "1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const char *p = write_bytes("long.obj", text, (size_t)n);
    CHECK(info(&r, p, "") == 0, "a 305-character number: %s", r.err);
}

SS_TEST(inward_closed_meshes_are_reported_and_turned_outward)
{
    cli_result r;
    const char *p = cli_write_file(dir, "inward.obj",
                                   "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                                   "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n");
    CHECK(info(&r, p, "--json") == 0 && contains(r.out, "\"volume\": -8") && contains(r.out, "wound inward"),
          "no warning: %s", r.out);
    CHECK(info(&r, p, "--json --fix-orientation") == 0 && contains(r.out, "\"volume\": 8") &&
              !contains(r.out, "wound inward"),
          "not turned outward: %s", r.out);
    char args[1400];
    snprintf(args, sizeof args, "subdivide '%s' -o '%s/out.obj' --levels 1 --fix-orientation", p, dir);
    CHECK(cli_run(&r, args) == 0, "%s", r.err);
    snprintf(args, sizeof args, "%s/out.obj", dir);
    CHECK(info(&r, args, "--json") == 0 && contains(r.out, "\"volume\": ") && !contains(r.out, "\"volume\": -"),
          "the refined mesh faces inward: %s", r.out);
    remove(args);
}

int main(void)
{
    dir = cli_tmpdir();
    snprintf(cube, sizeof cube, "%s",
             cli_write_file(dir, "cube.obj",
                            "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"));
    SS_RUN(other_formats_are_named);
    SS_RUN(utf16_is_recognised);
    SS_RUN(nul_bytes_are_refused_with_their_line);
    SS_RUN(reading_is_held_to_the_budget);
    SS_RUN(every_error_names_the_file_with_one_prefix);
    SS_RUN(output_is_escaped);
    SS_RUN(p_file_follows_the_rules_of_p);
    SS_RUN(long_number_words_are_read);
    SS_RUN(inward_closed_meshes_are_reported_and_turned_outward);
    SS_TEST_EXIT();
}
