/* render_peer - the same frames as bench_render through Mesa's llvmpipe
 * (OpenGL ES 3.0 on a surfaceless EGL display, rendering into framebuffer
 * objects), as the peer of the software renderer.
 *
 *   LP_NUM_THREADS=N EGL_PLATFORM=surfaceless LIBGL_ALWAYS_SOFTWARE=1 \
 *     render_peer MESH.obj LEVEL [--aa msaa|ssaa] [--frames F] [--size S] [--png OUT]
 *
 * The scene is bench_render's (render_bench.h), drawn with the camera
 * ss_camera_fit gives, the same key/fill Blinn-Phong in a fragment shader,
 * two-sided (gl_FrontFacing), into an sRGB colour buffer:
 *   msaa  4x multisampling at S x S, resolved by a blit (shading once per
 *         pixel and triangle - what a GPU application would do);
 *   ssaa  a 2S x 2S single-sampled buffer shaded per sample, filtered down
 *         by a linear blit (the same work as bench_render's 2x2 supersampling).
 * Vertex and index buffers are uploaded once (upload_ms); a frame is clear,
 * draw, resolve and glReadPixels of the S x S image into memory. */
#include "render_bench.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <math.h>

static const char *prog = "render_peer";

static void fail(const char *what)
{
    fprintf(stderr, "%s: %s (EGL error 0x%x, GL error 0x%x)\n", prog, what, (unsigned)eglGetError(),
            (unsigned)glGetError());
    exit(1);
}

static const char vs_src[] =
    "#version 300 es\n"
    "uniform mat4 u_view; uniform mat4 u_proj;\n"
    "in vec3 a_pos; in vec3 a_nrm;\n"
    "out vec3 v_nrm; out vec3 v_pos;\n"
    "void main() {\n"
    "  vec4 p = u_view * vec4(a_pos, 1.0);\n"
    "  v_pos = p.xyz; v_nrm = mat3(u_view) * a_nrm;\n"
    "  gl_Position = u_proj * p;\n"
    "}\n";

/* The same lighting as src/render/shade_modes.c (shade_phong). */
static const char fs_src[] =
    "#version 300 es\n"
    "precision highp float;\n"
    "uniform vec3 u_key; uniform vec3 u_fill; uniform vec3 u_mat;\n"
    "in vec3 v_nrm; in vec3 v_pos;\n"
    "out vec4 o_col;\n"
    "void main() {\n"
    "  vec3 n = normalize(v_nrm); if (!gl_FrontFacing) n = -n;\n"
    "  vec3 v = normalize(v_pos);\n"
    "  float dk = dot(n, u_key), df = dot(n, u_fill);\n"
    "  float diff = 0.08 + 0.80 * max(dk, 0.0) + 0.28 * max(df, 0.0);\n"
    "  float spec = 0.0;\n"
    "  if (dk > 0.0) { float nh = dot(n, normalize(u_key - v)); if (nh > 0.0) spec = 0.30 * pow(nh, 48.0); }\n"
    "  o_col = vec4(u_mat * diff + spec, 1.0);\n"
    "}\n";

static GLuint shader(GLenum type, const char *src)
{
    GLuint s = glCreateShader(type);
    glShaderSource(s, 1, &src, NULL);
    glCompileShader(s);
    GLint ok = 0;
    glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(s, sizeof log, NULL, log);
        fprintf(stderr, "%s: shader: %s\n", prog, log);
        exit(1);
    }
    return s;
}

static GLuint framebuffer(int w, int h, int samples, GLuint *colour, GLuint *depth)
{
    GLuint fb;
    glGenFramebuffers(1, &fb);
    glBindFramebuffer(GL_FRAMEBUFFER, fb);
    glGenRenderbuffers(1, colour);
    glBindRenderbuffer(GL_RENDERBUFFER, *colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_SRGB8_ALPHA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *colour);
    if (depth) {
        glGenRenderbuffers(1, depth);
        glBindRenderbuffer(GL_RENDERBUFFER, *depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, *depth);
    }
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) fail("incomplete framebuffer");
    return fb;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: render_peer MESH LEVEL [--aa msaa|ssaa] [--frames F] [--size S] [--png OUT]\n");
        return 2;
    }
    int levels = atoi(argv[2]), frames = 5, size = 1024, ssaa = 0;
    const char *png = NULL;
    for (int i = 3; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--frames")) frames = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--size")) size = atoi(argv[i + 1]);
        else if (!strcmp(argv[i], "--aa")) ssaa = !strcmp(argv[i + 1], "ssaa");
        else if (!strcmp(argv[i], "--png")) png = argv[i + 1];
        else { fprintf(stderr, "%s: unknown option %s\n", prog, argv[i]); return 2; }
    }
    if (frames < 1 || frames > 1000) frames = 5;
    if (size < 16 || size > 8192) size = 1024;

    ss_shade_result res;
    bench_load(prog, argv[1], levels, &res);
    ss_scene sc = { 0 };
    sc.num_vertices = res.num_vertices;
    sc.positions = res.positions;
    ss_camera cam;
    ss_error err = { 0 };
    if (ss_camera_fit(&sc, NULL, &cam, &err) != SS_OK) bench_die(prog, "camera", &err);

    /* EGL: a surfaceless Mesa display, an OpenGL ES 3 context, no surface. */
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    EGLDisplay dpy = get_display ? get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL)
                                 : eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (dpy == EGL_NO_DISPLAY || !eglInitialize(dpy, NULL, NULL)) fail("no EGL display");
    static const EGLint cfg_attr[] = { EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE,
                                       EGL_PBUFFER_BIT, EGL_NONE };
    EGLConfig cfg;
    EGLint ncfg = 0;
    if (!eglChooseConfig(dpy, cfg_attr, &cfg, 1, &ncfg) || ncfg < 1) {
        static const EGLint any[] = { EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE };
        if (!eglChooseConfig(dpy, any, &cfg, 1, &ncfg) || ncfg < 1) fail("no EGL config");
    }
    eglBindAPI(EGL_OPENGL_ES_API);
    static const EGLint ctx_attr[] = { EGL_CONTEXT_MAJOR_VERSION, 3, EGL_NONE };
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, ctx_attr);
    if (ctx == EGL_NO_CONTEXT || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) fail("no context");
    const char *renderer = (const char *)glGetString(GL_RENDERER);

    /* Vertex data as floats, triangles fanned as bench_render splits them. */
    double u0 = bench_now_ms();
    size_t nv = res.num_vertices, ntri = res.face_start[res.num_faces] - 2 * (size_t)res.num_faces;
    float *vb = malloc(sizeof(float) * 6 * nv);
    uint32_t *ib = malloc(sizeof(uint32_t) * 3 * ntri);
    if (!vb || !ib) fail("out of memory");
    for (size_t v = 0; v < nv; v++)
        for (int k = 0; k < 3; k++) {
            vb[6 * v + k] = (float)res.positions[3 * v + k];
            vb[6 * v + 3 + k] = (float)res.limit_normals[3 * v + k];
        }
    size_t t = 0;
    for (uint32_t f = 0; f < res.num_faces; f++) {
        const uint32_t *fv = res.face_verts + res.face_start[f];
        uint32_t n = res.face_start[f + 1] - res.face_start[f];
        for (uint32_t j = 1; j + 1 < n; j++, t++) {
            ib[3 * t] = fv[0];
            ib[3 * t + 1] = fv[j];
            ib[3 * t + 2] = fv[j + 1];
        }
    }
    GLuint prog_id = glCreateProgram();
    glAttachShader(prog_id, shader(GL_VERTEX_SHADER, vs_src));
    glAttachShader(prog_id, shader(GL_FRAGMENT_SHADER, fs_src));
    glBindAttribLocation(prog_id, 0, "a_pos");
    glBindAttribLocation(prog_id, 1, "a_nrm");
    glLinkProgram(prog_id);
    GLint linked = 0;
    glGetProgramiv(prog_id, GL_LINK_STATUS, &linked);
    if (!linked) fail("program link");
    glUseProgram(prog_id);
    GLuint bufs[2];
    glGenBuffers(2, bufs);
    glBindBuffer(GL_ARRAY_BUFFER, bufs[0]);
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(sizeof(float) * 6 * nv), vb, GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, bufs[1]);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, (GLsizeiptr)(sizeof(uint32_t) * 3 * ntri), ib, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)0);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)(3 * sizeof(float)));

    /* Camera: view rows right, up, back; projection x_ndc = scale x / d, as
     * ss_camera (the viewport is the whole square image). */
    float view[16] = { 0 }, proj[16] = { 0 };
    for (int k = 0; k < 3; k++) {
        view[4 * k + 0] = (float)cam.right[k];
        view[4 * k + 1] = (float)cam.up[k];
        view[4 * k + 2] = (float)cam.back[k];
    }
    for (int r = 0; r < 3; r++) {
        const double *row = r == 0 ? cam.right : r == 1 ? cam.up : cam.back;
        view[12 + r] = (float)-(row[0] * cam.eye[0] + row[1] * cam.eye[1] + row[2] * cam.eye[2]);
    }
    view[15] = 1;
    double R = cam.scene_radius, zn = 0.25 * R, zf = 20 * R;
    proj[0] = proj[5] = (float)cam.scale;
    proj[10] = (float)((zf + zn) / (zn - zf));
    proj[11] = -1;
    proj[14] = (float)(2 * zf * zn / (zn - zf));
    glUniformMatrix4fv(glGetUniformLocation(prog_id, "u_view"), 1, GL_FALSE, view);
    glUniformMatrix4fv(glGetUniformLocation(prog_id, "u_proj"), 1, GL_FALSE, proj);
    double key[3] = { -0.45, 0.55, 0.70 }, fill[3] = { 0.70, -0.15, 0.45 };
    double lk = sqrt(key[0] * key[0] + key[1] * key[1] + key[2] * key[2]);
    double lf = sqrt(fill[0] * fill[0] + fill[1] * fill[1] + fill[2] * fill[2]);
    glUniform3f(glGetUniformLocation(prog_id, "u_key"), (float)(key[0] / lk), (float)(key[1] / lk), (float)(key[2] / lk));
    glUniform3f(glGetUniformLocation(prog_id, "u_fill"), (float)(fill[0] / lf), (float)(fill[1] / lf), (float)(fill[2] / lf));
    double m = pow((0.78 + 0.055) / 1.055, 2.4), m2 = pow((0.76 + 0.055) / 1.055, 2.4);
    glUniform3f(glGetUniformLocation(prog_id, "u_mat"), (float)m, (float)m, (float)m2);

    int rw = ssaa ? 2 * size : size;
    GLuint c0, d0, c1;
    GLuint fb_draw = framebuffer(rw, rw, ssaa ? 0 : 4, &c0, &d0);
    GLuint fb_out = framebuffer(size, size, 0, &c1, NULL);
    glEnable(GL_DEPTH_TEST);
    uint8_t *pixels = malloc(4 * (size_t)size * size);
    if (!pixels) fail("out of memory");
    glFinish();
    double upload = bench_now_ms() - u0;

    double *tm = malloc(sizeof *tm * (size_t)frames), *cpu = malloc(sizeof *cpu * (size_t)frames), first = 0;
    if (!tm || !cpu) fail("out of memory");
    for (int f = -1; f < frames; f++) {
        double f0 = bench_now_ms(), u0 = bench_cpu_ms();
        glBindFramebuffer(GL_FRAMEBUFFER, fb_draw);
        glViewport(0, 0, rw, rw);
        glClearColor(1, 1, 1, 1);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glDrawElements(GL_TRIANGLES, (GLsizei)(3 * ntri), GL_UNSIGNED_INT, 0);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fb_draw);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fb_out);
        glBlitFramebuffer(0, 0, rw, rw, 0, 0, size, size, GL_COLOR_BUFFER_BIT, ssaa ? GL_LINEAR : GL_NEAREST);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fb_out);
        glReadPixels(0, 0, size, size, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
        double dt = bench_now_ms() - f0;
        if (f < 0) first = dt;
        else { tm[f] = dt; cpu[f] = bench_cpu_ms() - u0; }
    }
    if (glGetError() != GL_NO_ERROR) fail("GL error while drawing");
    if (png) {
        ss_image img = { 0 };
        if (ss_image_alloc(&img, (uint32_t)size, (uint32_t)size, NULL, &err) != SS_OK) bench_die(prog, "image", &err);
        for (int y = 0; y < size; y++) /* GL rows run bottom to top */
            for (int x = 0; x < size; x++)
                memcpy(img.rgb + 3 * ((size_t)y * size + x), pixels + 4 * ((size_t)(size - 1 - y) * size + x), 3);
        if (ss_png_write(&img, png, &err) != SS_OK) bench_die(prog, png, &err);
        ss_image_free(&img);
    }
    qsort(tm, (size_t)frames, sizeof *tm, bench_cmp_double);
    qsort(cpu, (size_t)frames, sizeof *cpu, bench_cmp_double);
    const char *thr = getenv("LP_NUM_THREADS");
    printf("RESULT peer=llvmpipe-%s renderer=\"%s\" faces=%u tris=%zu threads=%s size=%d upload_ms=%.1f "
           "first_ms=%.1f min_ms=%.1f median_ms=%.1f cpu_min_ms=%.1f\n",
           ssaa ? "ssaa" : "msaa4", renderer ? renderer : "?", res.num_faces, ntri, thr ? thr : "default",
           size, upload, first, tm[0], tm[frames / 2], cpu[0]);
    free(tm);
    free(cpu);
    free(pixels);
    free(vb);
    free(ib);
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(dpy, ctx);
    eglTerminate(dpy);
    ss_shade_result_free(&res);
    return 0;
}
