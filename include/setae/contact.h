/* setae/contact.h: the contact solve of one time level of the discrete pillar array (eq. 19): the
 * pillar forces P under a rigid punch, given the effective compliance of the step and each pillar's
 * gap; a service the time stepper calls (Tamaas-style), not part of it.
 *
 * Conventions (those of eq. 19 and of setae's Q). Compressive forces are positive; the punch
 * presses down; displacements delta are positive into the array. In one time level the tip
 * displacement of pillar j is
 *     w_j = beta (C P)_j + u_j^hist                                               [length]
 * with C the compliance matrix per unit E_inf* (setae/lattice.h, 1/length), beta > 0 the factor of
 * the step (the stepper passes beta = beta_step / E_inf*, 1/pressure, so that beta C is in
 * length/force) and u^hist the part of the tip displacement that the past loads leave. The punch
 * surface over pillar j is at delta0 - f(x_j). The Signorini conditions (the paper's eqs. 16-18,
 * per pillar; their numbering is taken from the brief, the paper's text is not in this tree):
 *     no penetration:  w_j >= delta0 - f(x_j),
 *     no adhesion:     P_j >= 0,
 *     complementarity: P_j (w_j - delta0 + f(x_j)) = 0.
 * With the gap h_j = delta0 - f(x_j) - u_j^hist (the approach the pillar would have to follow,
 * positive where the punch overlaps the unloaded tip), and the residual gap
 *     r_j = beta (C P)_j - h_j = w_j - (delta0 - f(x_j))                          [length],
 * these are the linear complementarity problem (LCP)
 *     P >= 0,   r = beta C P - h >= 0,   P . r = 0.
 * A pillar with h_j <= 0 and no loaded neighbour stays free (P_j = 0, r_j = -h_j >= 0); with
 * backing none (C = c0 I) the solution is P_j = max(0, h_j)/(beta c0).
 *
 * Attached pillars. An optional mask (attached[j] != 0) marks pillars that are still bonded to the
 * punch: their rows are equalities, r_j = 0, with P_j of any sign (tension down to -P_c is the
 * adhesive pillars' business). The solve does not enforce a lower bound: detachment, at P_j = -P_c
 * or by any other law, is the stepper's event, and a returned P_j < -P_c says that the event lies
 * inside the step. The other pillars take part in the complementarity. So the problem is the mixed
 * LCP: rows E (attached) r_E = 0; rows F (the rest) P_F >= 0, r_F >= 0, P_F . r_F = 0. With C
 * symmetric positive definite it has exactly one solution; it minimizes the energy
 *     Pi(P) = (1/2) P . beta C P - h . P   subject to P_F >= 0.
 *
 * The residual (what both solvers report and the tolerance applies to), in length units:
 *     phi_j = r_j                          for j attached,
 *     phi_j = min(beta c0 P_j, r_j)        otherwise   (c0 = C_jj, the same for every pillar),
 *     residual = max_j |phi_j| / max_j |h_j|       (0 when h = 0; then P = 0).
 * phi = 0 exactly at the solution; beta c0 P_j is the displacement the pillar's own force makes,
 * so the residual is a tip-position error relative to the largest gap.
 *
 * Two solvers:
 *  - setae_contact_solve: the Polonsky-Keer constrained conjugate gradient (Wear 231, 1999, the
 *    displacement-driven form that Tamaas' PolonskyKeerRey uses), matrix-free on the plan's product
 *    (FFT or dense), warm-started from the caller's P. Per iteration two products (A t for the step
 *    length and A P for the exact gap, so round-off does not accumulate) and O(N) work. CG runs on
 *    the current contact set {P_j > 0} and the attached pillars; a pillar that overlaps while free
 *    enters with P_j = -tau r_j and restarts the conjugation (delta = 0); one that would go
 *    negative is set free (P_j = 0); when the contact set has no direction (empty, or r = 0 on
 *    it) while free pillars overlap, those enter with their uncoupled force -r_j/(beta c0). The
 *    stopping test is the residual below, computed from a fresh product, so a slow iteration can
 *    cost time but not accuracy. Chosen over a primal-dual active set (semismooth Newton) with
 *    SUNDIALS' PCG because it is the same Krylov work without an outer loop: the active set is
 *    updated at every CG step instead of once per Newton step, a warm start from the previous time
 *    level is simply the initial P, it needs no new link dependency, and it is the method the FFT
 *    contact codes use for exactly this step (Tamaas MaxwellViscoelastic). It is unpreconditioned:
 *    the iterations grow with the condition number of C on the contact set (see validation/README).
 *  - setae_contact_solve_dense: the exact reference for small N. Block principal pivoting
 *    (Judice & Pires, Comput. Oper. Res. 21, 1994) on the dense matrix: for a trial contact set
 *    S (attached pillars always in S), solve beta C_SS P_S = h_S by Cholesky (GSL), P = 0 off S,
 *    then exchange every infeasible pillar (P_j < 0 in S, r_j < 0 off S); when the number of
 *    infeasible pillars fails to decrease three times in a row, exchange only the one of largest
 *    index (Murty's rule), which terminates in finitely many exchanges for a positive definite
 *    matrix. The result is exact up to the rounding of the Cholesky solves (the sign tests use a
 *    tolerance of 1e-12 of the scale, so that a degenerate pillar, P_j = r_j = 0 to round-off,
 *    does not cycle). Cost O(|S|^3) per exchange, a few exchanges; the matrix takes 8 N^2 bytes.
 *    GSL's Cholesky (gsl_linalg_cholesky_decomp1, blocked) instead of LAPACK: no new dependency,
 *    and Debian's liblapack is the unoptimized reference implementation, no faster.
 *
 * Errors (setae/error.h; P is then left as it came in, except for SETAE_ERR_SOLVER after
 * iterations began, where it holds the last iterate, and st->msg says why):
 *   SETAE_ERR_INVALID  a NULL C, h, P or opt where required, n != setae_toeplitz_nsites(C),
 *                      beta not finite or <= 0, a non-finite h_j or warm-start P_j, tol not in
 *                      (0, 1), c0 = C_jj <= 0;
 *   SETAE_ERR_UNSUPPORTED  the dense solver with n > SETAE_TOEPLITZ_DENSE_MAX;
 *   SETAE_ERR_NOMEM    an allocation failed;
 *   SETAE_ERR_SOLVER   C is not positive definite (a Cholesky failure, or a CG direction with
 *                      t . C t <= 0), the iteration cap was reached before the tolerance, or a
 *                      non-finite value appeared; never a silently wrong P. Definiteness is seen
 *                      only where the solve looks: on the contact sets it factorizes and the CG
 *                      directions it takes. A P returned with SETAE_OK satisfies the conditions
 *                      to the tolerance either way. */
#ifndef SETAE_CONTACT_H
#define SETAE_CONTACT_H

#include <stddef.h>

#include "setae/toeplitz.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Options of the iterative solve. */
typedef struct {
  double tol;      /* the relative residual to reach (see above), in (0, 1); 1e-10 is typical */
  size_t max_iter; /* the iteration cap; 0 means the default, 10 N + 100 */
} setae_contact_options;

/* What a solve did (filled on success and on failure when st is not NULL). */
typedef struct {
  size_t iterations; /* CG iterations, or principal-pivoting exchanges of the dense solver */
  size_t products;   /* products C x */
  size_t n_contact;  /* pillars not attached with P_j > 0 */
  size_t n_attached; /* pillars marked attached */
  double residual;   /* the final relative residual (see above) */
  double p_min_attached; /* the smallest P_j of an attached pillar (+inf when none) [force] */
  char msg[160];     /* "" on success, else the reason of the failure */
} setae_contact_stats;

/* The Polonsky-Keer constrained CG. Inputs: the plan C of n sites (FFT or dense, setae/toeplitz.h;
 * C_kl per unit E_inf*), beta > 0, the gaps h[n] [length], the mask attached[n] (NULL: none
 * attached), opt (tol, cap). P[n] is the warm start on entry (its free pillars' negative values are
 * set to 0; pass zeros for a cold start, which then starts from the uncoupled solution
 * max(0, h_j)/(beta c0)) and the solution on return. The plan is used for products (not
 * thread-safe per plan, see setae/toeplitz.h). st may be NULL. Returns SETAE_OK when
 * residual <= tol, else a code listed above. */
int setae_contact_solve(setae_toeplitz *C, size_t n, double beta, const double h[],
                        const unsigned char attached[], const setae_contact_options *opt,
                        double P[], setae_contact_stats *st);

/* The exact dense reference (block principal pivoting with Cholesky), same problem and arguments;
 * P is output only. n <= SETAE_TOEPLITZ_DENSE_MAX (it allocates 2 n^2 doubles). */
int setae_contact_solve_dense(setae_toeplitz *C, size_t n, double beta, const double h[],
                              const unsigned char attached[], double P[],
                              setae_contact_stats *st);

/* The residual gap r = beta C P - h [length] of a given P (one product) and, when res is not NULL,
 * the relative residual defined above (for h = 0: max_j |phi_j| in length units). Same argument
 * checks; r must not overlap P or h. */
int setae_contact_gap(setae_toeplitz *C, size_t n, double beta, const double h[],
                      const unsigned char attached[], const double P[], double r[],
                      double *res);

#ifdef __cplusplus
}
#endif
#endif
