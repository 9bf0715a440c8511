/* analysis/eigen_internal.h - what eigen.c shares with eigen_rules.c (the
 * matrices of dart, crease and corner neighbourhoods).  (Internal header.) */
#ifndef SS_ANALYSIS_EIGEN_INTERNAL_H
#define SS_ANALYSIS_EIGEN_INTERNAL_H
#include "subshade/analysis.h"

/* Eigenvalues closer than this are one eigenvalue (dgeev resolves a
 * semisimple double eigenvalue to about 1e-15; leave room for Jordan blocks
 * of zero or tiny eigenvalues, which never reach lambda or mu). */
#define SS_EIGEN_SAME 1e-8
/* A stencil weight below this is rounding, not support. */
#define SS_EIGEN_ZERO 1e-14

/* Child vertex index (level 1 of the refined star t) of every two-ring slot
 * sv of a valence-n star; returns 0 on success or the failing slot + 1. */
uint32_t ss_eig_child_slots(const ss_topology *t, ss_scheme scheme, uint32_t n, const uint32_t *sv,
                            uint32_t *child);
/* qsort order of eigenvalues: by modulus, largest first. */
int ss_eig_cmp_values(const void *pa, const void *pb);
/* Eigenvalues of res->matrix (right eigenvectors into vr unless NULL) and its
 * limit mask res->left_dominant; what names the matrix in messages. */
ss_result ss_eig_decompose(ss_eigen_result *res, double *wr, double *wi, double *vr, const char *what,
                           ss_error *err);
/* Copies of v[from] (within SS_EIGEN_SAME) from index from on, at least 1. */
uint32_t ss_eig_run_length(const ss_eigenvalue *v, uint32_t from, uint32_t N);

/* ss_eigen_analyze for opts->rule other than SS_RULE_SMOOTH (eigen_rules.c). */
ss_result ss_eig_rule_analyze(ss_eigen_result *res, ss_scheme scheme, uint32_t size,
                              const ss_eigen_options *opts, ss_error *err);
#endif
