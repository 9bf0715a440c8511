/* analysis/lapack.h - the one LAPACK routine the analysis needs, and a small
 * wrapper that does the workspace query.  (Internal header.) */
#ifndef SS_ANALYSIS_LAPACK_H
#define SS_ANALYSIS_LAPACK_H
#include <stddef.h>

/* LAPACK dgeev: eigenvalues and optionally left/right eigenvectors of a real
 * general matrix (column-major).  The trailing size_t arguments are the
 * hidden lengths of the two character arguments that gfortran-built LAPACK
 * expects. */
void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda,
            double *wr, double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr,
            double *work, const int *lwork, int *info, size_t jobvl_len, size_t jobvr_len);

/* Eigen-decompose the n x n column-major matrix a (overwritten).  wr, wi: n
 * doubles each.  vl, vr: n*n doubles or NULL (not computed).  Returns the
 * LAPACK info (0 = success, > 0 = QR failed to converge), or -1000 when
 * memory ran out. */
int ss_lapack_eig(int n, double *a, double *wr, double *wi, double *vl, double *vr);
#endif
