/* Rules of one sector (see sector.h). */
#include "sector.h"

void ss_sector_limit_masks(int cc, int corner, int n, ss_mask *pos, ss_mask *tu, ss_mask *tv)
{
    if (corner) { /* the two crease curves leave the vertex along its bounding edges */
        ss_mask_clear(pos, n + 1, cc ? n : 0);
        ss_mask_clear(tu, n + 1, cc ? n : 0);
        ss_mask_clear(tv, n + 1, cc ? n : 0);
        pos->vertex = 1.0;
        tu->vertex = tv->vertex = -1.0;
        tu->edge[0] = 1.0;
        tv->edge[n] = 1.0;
        return;
    }
    /* a crease sector is a boundary vertex's neighbourhood of its own faces */
    ss_hood h = { n + 1, n, 1, 0 };
    if (cc) ss_catmark_limit_masks(&h, pos, tu, tv);
    else ss_loop_limit_masks(&h, pos, tu, tv);
}

int ss_sector_is_extraordinary(int cc, ss_sector_ev_rule how, ss_vertex_rule rule, int faces, int valence,
                               int smooth_ev)
{
    if (rule == SS_RULE_SMOOTH) return smooth_ev;
    const int regular_crease = cc ? 2 : 3; /* faces of a regular boundary vertex */
    switch (how) { /* ssss's choices read the whole vertex, as ssss does */
    case SS_SECTOR_EV_REGULAR: return smooth_ev;
    case SS_SECTOR_EV_BOUNDARY: return valence != regular_crease + 1;
    case SS_SECTOR_EV_ZERO: return 0;
    default: break;
    }
    /* Theorem 1 per sector: regular only where the sector matrix has the
     * regular spectrum 1, 1/2, 1/2, 1/4 (the table in shade.h, "Sectors") */
    switch (rule) {
    case SS_RULE_DART: return 1;                        /* mu > lambda^2 at every valence */
    case SS_RULE_CREASE: return faces != regular_crease; /* the cross eigenvalue is not 1/2 */
    case SS_RULE_CORNER: return faces != 1;              /* a third eigenvalue 1/2 or more; Loop's
                                                            one-face corner has mu = 1/8 < lambda^2,
                                                            so n_L is C^1 there */
    default: return smooth_ev;
    }
}
