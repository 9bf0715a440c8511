/* lapack.c - dgeev with its workspace query (see lapack.h). */
#include "analysis/lapack.h"

#include <stdlib.h>

int ss_lapack_eig(int n, double *a, double *wr, double *wi, double *vl, double *vr)
{
    const char jl = vl ? 'V' : 'N', jr = vr ? 'V' : 'N';
    int lwork = -1, info = 0, ldv = n;
    double dummy = 0.0, query = 0.0;
    /* LAPACK wants a valid pointer and ld >= 1 even for vectors it does not compute. */
    double *l = vl ? vl : &dummy, *r = vr ? vr : &dummy;
    int ldl = vl ? ldv : 1, ldr = vr ? ldv : 1;
    dgeev_(&jl, &jr, &n, a, &n, wr, wi, l, &ldl, r, &ldr, &query, &lwork, &info, 1, 1);
    if (info != 0) return info;
    lwork = (int)query;
    if (lwork < 4 * n) lwork = 4 * n;
    double *work = malloc((size_t)lwork * sizeof *work);
    if (!work) return -1000;
    dgeev_(&jl, &jr, &n, a, &n, wr, wi, l, &ldl, r, &ldr, work, &lwork, &info, 1, 1);
    free(work);
    return info;
}
