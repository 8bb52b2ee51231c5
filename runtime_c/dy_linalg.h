/* dy_linalg.h - small dense solvers for the generated code: no allocation, row-major.
 *
 * The mass matrix M z' = Q of a multibody model is solved with dy_cholesky_solve,
 * the kinematics K y' = z of body-fixed speeds with dy_lu_solve. On failure
 * (M not positive definite, K singular) b is filled with NaN, which the solver
 * driver reports as a failing right-hand side.
 */
#ifndef DY_LINALG_H
#define DY_LINALG_H

/* A (n x n, lower triangle read) = L L^T; b <- A^-1 b. A is overwritten. 0 on success. */
int dy_cholesky_solve(int n, double *a, double *b);

/* A (n x n) = P L U with partial pivoting; b <- A^-1 b. A is overwritten. 0 on success. */
int dy_lu_solve(int n, double *a, double *b);

#endif /* DY_LINALG_H */
