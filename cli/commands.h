/* cli/commands.h - the command table of `subshade`, one X(name, summary)
 * line per sub-command.  Each is implemented as
 *     int ss_cmd_NAME(int argc, char **argv);   (argv[0] is the command name)
 * in cli/cmd_NAME.c and returns the process exit status: 0 success,
 * 2 for every refusal: bad input or usage, a limit, out of memory (a message
 * was printed to stderr). */
#define SS_COMMAND_LIST(X)                                                                   \
    X(info,      "MESH [--json]: counts, histograms, extraordinary vertices, warnings")     \
    X(subdivide, "MESH -o OUT.obj|.ply|.glb|.gltf [--levels N] [--limit] ...: refine a mesh")  \
    X(shade,     "MESH -o OUT.obj|.ply|.glb|.gltf [--normals nL|nS|A1..A4] [--p P] ...: shading normals") \
    X(analyze,   "eigen|profile|smoothness ...: Theorem 1's eigenvalues, Figures 2-3, C1 measured") \
    X(render,    "MESH -o OUT.png [--mode shaded|isophotes|reflection|weights|angle|ev] ...: a picture") \
    X(compare,   "MESH -o SHEET.png [--fields nL,nS,A1..A4] [--modes ..] [--sweep p=..]: a sheet") \
    X(view,      "MESH -o VIEW.html [shade options]: one HTML file, the blend live in a browser") \
    X(demo,      "--out DIR: shade the built-in mesh, write its limit OBJ and a comparison sheet")
