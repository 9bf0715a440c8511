/* cli/info_sharp.h - the sharpness part of `subshade info`. */
#ifndef SS_CLI_INFO_SHARP_H
#define SS_CLI_INFO_SHARP_H
#include "subshade.h"

#include <stdio.h>

#define SS_INFO_SHARP_BINS 11 /* (0,1], (1,2], .. (9,10), infinite */
#define SS_INFO_SHARP_LISTED 20

typedef struct ss_info_sharp {
    uint32_t edges, corners;          /* tagged edges with sharpness > 0, vertices with corner sharpness > 0 */
    uint32_t edge_hist[SS_INFO_SHARP_BINS], corner_hist[SS_INFO_SHARP_BINS];
    uint32_t rules[4];                /* vertices touched by a tag, by OpenSubdiv's rule */
    uint32_t listed[4][SS_INFO_SHARP_LISTED];
    ss_boundary boundary;             /* the rules' boundary mode (the file's request, else corner) */
} ss_info_sharp;

void ss_info_sharp_collect(ss_info_sharp *s, const ss_topology *t, const ss_mesh *m);
void ss_info_sharp_text(FILE *f, const ss_info_sharp *s, const ss_mesh *m);
void ss_info_sharp_json(FILE *f, const ss_info_sharp *s, const ss_mesh *m);
#endif
