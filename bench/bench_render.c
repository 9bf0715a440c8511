/* bench_render - time per frame of the software renderer.
 *
 *   bench_render MESH.obj LEVEL [--threads N] [--frames F] [--size S] [--samples K]
 *                [--mode M] [--png OUT.png]
 *
 * The mesh is shaded to LEVEL once (not timed); then F frames (default 5,
 * after a first frame that allocates the working memory) of ss_render at S x S (default 1024) with K
 * samples per pixel (default 4) are timed, each a whole frame from the
 * scene in memory to the sRGB image.  Prints
 *   RESULT peer=subshade tris=T threads=N min_ms=.. median_ms=..  */
#include "render_bench.h"

int main(int argc, char **argv)
{
    const char *prog = "bench_render", *png = NULL;
    if (argc < 3) {
        fprintf(stderr, "usage: bench_render MESH LEVEL [--threads N] [--frames F] [--size S] "
                        "[--samples K] [--mode M] [--png OUT]\n");
        return 2;
    }
    int levels = atoi(argv[2]), threads = 1, frames = 5, size = 1024, samples = 4;
    ss_render_mode mode = SS_RENDER_SHADED;
    for (int i = 3; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--threads")) threads = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--frames")) frames = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--size")) size = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--samples")) samples = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--png")) png = argv[i + 1];
        else if (!strcmp(argv[i], "--mode")) {
            ss_error e;
            if (ss_render_mode_parse(argv[i + 1], &mode, &e) != SS_OK) bench_die(prog, "mode", &e);
        } else {
            fprintf(stderr, "bench_render: unknown option %s\n", argv[i]);
            return 2;
        }
    }
    if (frames < 1 || frames > 1000) frames = 5;
    ss_shade_result res;
    bench_load(prog, argv[1], levels, &res);
    ss_scene sc = { 0 };
    sc.num_vertices = res.num_vertices;
    sc.positions = res.positions;
    sc.num_faces = res.num_faces;
    sc.face_start = res.face_start;
    sc.face_verts = res.face_verts;
    sc.normals = res.limit_normals;
    ss_render_options o = { 0 };
    o.width = o.height = (uint32_t)size;
    o.samples = (uint32_t)samples;
    o.threads = (uint32_t)threads;
    o.mode = mode;
    /* The camera is fitted once and working memory is reused from frame to
     * frame, as a viewer would (render_peer also sets its camera up once). */
    ss_camera cam;
    ss_error ferr = { 0 };
    if (ss_camera_fit(&sc, &o, &cam, &ferr) != SS_OK) bench_die(prog, "camera", &ferr);
    o.camera = &cam;
    o.buffers = ss_render_buffers_new();
    ss_error err = { 0 };
    ss_image img = { 0 };
    double *t = malloc(sizeof *t * (size_t)frames), *cpu = malloc(sizeof *cpu * (size_t)frames);
    if (!t || !cpu) return 1;
    double c0 = bench_now_ms();
    if (ss_render(&sc, &o, &img, &err) != SS_OK) bench_die(prog, "render", &err); /* first frame */
    double cold = bench_now_ms() - c0;
    if (png && ss_png_write(&img, png, &err) != SS_OK) bench_die(prog, png, &err);
    ss_image_free(&img);
    for (int f = 0; f < frames; f++) {
        double t0 = bench_now_ms(), u0 = bench_cpu_ms();
        if (ss_render(&sc, &o, &img, &err) != SS_OK) bench_die(prog, "render", &err);
        t[f] = bench_now_ms() - t0;
        cpu[f] = bench_cpu_ms() - u0;
        ss_image_free(&img);
    }
    qsort(t, (size_t)frames, sizeof *t, bench_cmp_double);
    qsort(cpu, (size_t)frames, sizeof *cpu, bench_cmp_double);
    uint64_t tris = res.face_start[res.num_faces] - 2ull * res.num_faces;
    printf("RESULT peer=subshade faces=%u tris=%llu threads=%d size=%d samples=%d first_ms=%.1f min_ms=%.1f median_ms=%.1f cpu_min_ms=%.1f\n",
           res.num_faces, (unsigned long long)tris, threads, size, samples, cold, t[0], t[frames / 2], cpu[0]);
    ss_render_buffers_free(o.buffers);
    free(t);
    free(cpu);
    ss_shade_result_free(&res);
    return 0;
}
