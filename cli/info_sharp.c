/* The sharpness report of `subshade info` (see info_sharp.h). */
#include "info_sharp.h"

#include <string.h>

static int bin_of(float s)
{
    if (s >= SS_INFINITELY_SHARP) return SS_INFO_SHARP_BINS - 1;
    int b = (int)s; /* (b, b+1] holds s, so an integer s falls in the bin below it */
    if ((float)b == s) b--;
    return b < 0 ? 0 : b;
}

static const char *const rule_names[4] = { "smooth", "dart", "crease", "corner" };

void ss_info_sharp_collect(ss_info_sharp *s, const ss_topology *t, const ss_mesh *m)
{
    memset(s, 0, sizeof *s);
    s->boundary = m->boundary_request == SS_BOUNDARY_REQUEST_EDGE_ONLY ? SS_BOUNDARY_EDGE : SS_BOUNDARY_CORNER;
    for (uint32_t e = 0; e < t->num_edges; e++) {
        float v = ss_edge_sharpness(t, m, e);
        if (v > 0) s->edges++, s->edge_hist[bin_of(v)]++;
    }
    for (uint32_t v = 0; m->vertex_sharpness && v < t->num_vertices; v++)
        if (m->vertex_sharpness[v] > 0) s->corners++, s->corner_hist[bin_of(m->vertex_sharpness[v])]++;
    for (uint32_t v = 0; v < t->num_vertices; v++) {
        int touched = m->vertex_sharpness && m->vertex_sharpness[v] > 0;
        for (uint32_t i = t->vert_start[v]; !touched && i < t->vert_start[v + 1]; i++)
            touched = ss_edge_sharpness(t, m, t->vert_edges[i]) > 0;
        if (!touched) continue;
        ss_vertex_rule r = ss_vertex_rule_at(t, m, s->boundary, v);
        if (s->rules[r] < SS_INFO_SHARP_LISTED) s->listed[r][s->rules[r]] = v;
        s->rules[r]++;
    }
}

static void hist(FILE *f, const uint32_t *h, int json)
{
    int first = 1;
    for (int b = 0; b < SS_INFO_SHARP_BINS; b++) {
        if (!h[b]) continue;
        char label[32];
        if (b == SS_INFO_SHARP_BINS - 1) snprintf(label, sizeof label, "inf");
        else if (b == SS_INFO_SHARP_BINS - 2) snprintf(label, sizeof label, "(9,10)");
        else snprintf(label, sizeof label, "(%d,%d]", b, b + 1);
        fprintf(f, json ? "%s\"%s\": %u" : "%s%s:%u", first ? "" : json ? ", " : " ", label, h[b]);
        first = 0;
    }
    if (first && !json) fputc('-', f);
}

static const char *method_name(const ss_mesh *m)
{
    return m->crease_method == SS_CREASE_CHAIKIN ? "chaikin" : "uniform";
}

void ss_info_sharp_text(FILE *f, const ss_info_sharp *s, const ss_mesh *m)
{
    fprintf(f, "sharp edges: %u (sharpness:count ", s->edges);
    hist(f, s->edge_hist, 0);
    fprintf(f, "), sharp corners: %u (", s->corners);
    hist(f, s->corner_hist, 0);
    fprintf(f, "), creasing %s\n", method_name(m));
    fprintf(f, "vertices at sharp features (OpenSubdiv's rules, boundary %s):", ss_boundary_name(s->boundary));
    for (int r = 1; r < 4; r++) {
        fprintf(f, " %s %u", rule_names[r], s->rules[r]);
        for (uint32_t i = 0; i < s->rules[r] && i < SS_INFO_SHARP_LISTED; i++)
            fprintf(f, "%s%u", i ? " " : " (", s->listed[r][i]);
        if (s->rules[r]) fprintf(f, "%s)", s->rules[r] > SS_INFO_SHARP_LISTED ? " ..." : "");
        fputc(r < 3 ? ',' : '\n', f);
    }
}

void ss_info_sharp_json(FILE *f, const ss_info_sharp *s, const ss_mesh *m)
{
    fprintf(f, ",\n \"sharpness\": {\"edges\": %u, \"edge_histogram\": {", s->edges);
    hist(f, s->edge_hist, 1);
    fprintf(f, "}, \"corners\": %u, \"corner_histogram\": {", s->corners);
    hist(f, s->corner_hist, 1);
    fprintf(f, "}, \"crease_method\": \"%s\", \"rule_boundary\": \"%s\"", method_name(m), ss_boundary_name(s->boundary));
    for (int r = 1; r < 4; r++) {
        fprintf(f, ", \"%s\": {\"count\": %u, \"first\": [", rule_names[r], s->rules[r]);
        for (uint32_t i = 0; i < s->rules[r] && i < SS_INFO_SHARP_LISTED; i++)
            fprintf(f, "%s%u", i ? ", " : "", s->listed[r][i]);
        fprintf(f, "]}");
    }
    fputc('}', f);
}
