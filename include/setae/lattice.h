/* setae/lattice.h: the discrete pillar array (eq. 19): lattice sites of a patch and the compliance
 * coefficients C_jk between pillars (diagonal c0, backing-layer kernels none / halfspace / layer).
 *
 * Eq. 19 with the same material everywhere: E_inf* delta_j(t) = sum_k C_jk (Phi * dP_k)(t), where
 * E_inf* = E_inf/(1 - nu^2) is the relaxed reduced modulus [pressure], P_k the force on pillar k
 * [force] and delta_j the displacement of pillar tip j [length]. Every compliance here is given
 * PER UNIT E_inf*, so C_jk has the unit 1/length: for an elastic load, delta = C P / E_inf*.
 *
 * Sites (the contract). Square lattice: x = (i s, j s). Hexagonal: x = ((i + j/2) s,
 * j s sqrt(3)/2). s = spacing, (i, j) integers, a pillar always sits at the origin (i = j = 0).
 * Cell areas A_e = s^2 (square), (sqrt(3)/2) s^2 (hexagonal), as in setae/scene.h.
 * A site belongs to the patch when |x| <= radius; the test is made exactly in lattice units,
 *   square:     i^2 + j^2            <= (radius/s)^2 (1 + 8 DBL_EPSILON),
 *   hexagonal:  (2i + j)^2 + 3 j^2   <= 4 (radius/s)^2 (1 + 8 DBL_EPSILON),
 * with integer left-hand sides, so the site set is exactly symmetric under x -> -x and a site on
 * the circle up to rounding (radius = 5 s and the site (3, 4), say) is inside.
 *
 * Diagonal (eq. 19; the same lambda_f, lambda_s as `type = fibrillar`, eqs. 11-12):
 *   c0 = 1/lambda_f + 1/lambda_s,  lambda_f = pi b^2 (1 - nu^2)/l,  lambda_s = 2 b unless given.
 * Off-diagonal, by backing layer (`backing =`), d = |x_j - x_k| > 0 the centre distance:
 *   none      : C_jk = 0 (the paper's Section 4 assumption);
 *   halfspace : C_jk = 1/(pi d), the Boussinesq point load (w = P/(pi E* d));
 *   layer     : a layer of thickness H bonded to a rigid base, same nu (Carbone & Mangialardi,
 *               JMPS 2008, eq. A.30), point load:
 *                 C_jk = c(d) = (1/pi) int_0^inf K(xi H) J0(xi d) dxi,
 *                 K(x) = (2 kappa sinh 2x - 4x)/(2 kappa cosh 2x + 1 + kappa^2 + 4x^2),
 *                 kappa = 3 - 4 nu.
 *               Evaluated as H c = g(rho), rho = d/H, with the half-space part exact:
 *                 g(rho) = 1/(pi rho) - (1/pi) int_0^inf (1 - K(x)) J0(rho x) dx,
 *               where 1 - K(x) = (2 kappa e^{-2x} + 1 + kappa^2 + 4x + 4x^2)
 *                                / (2 kappa cosh 2x + 1 + kappa^2 + 4x^2)
 *               has no cancellation and decays like x^2 e^{-2x}.
 * Properties of the layer kernel (tests/test_validation_compliance.c checks each one):
 *   - thick layer: K -> 1, and c(d)/(1/(pi d)) = 1 - A0 d/H + O((d/H)^3), A0 = int_0^inf (1-K) dx;
 *   - the 2-D Fourier transform of c is c^(q) = int c(x) e^{-i q.x} dA = 2 K(|q| H)/|q| (from
 *     J0's Hankel pair: c = (1/2pi) int c^ J0(q r) q dq), so with K(x) = a1 x + a3 x^3 + ...
 *       int c dA = 2 a1 H = H (1 - 2nu)/(1 - nu)^2,   a1 = (1 - 2nu)/(2 (1 - nu)^2),
 *       int c r^2 dA = -8 a3 H^3   (a3 = 2/3 at nu = 1/2, the incompressible non-local layer);
 *     the first is the thin compressible limit: a smooth load p acts locally, E_inf* w = p int c dA,
 *     a Winkler foundation with k = E_inf*(1 - nu)^2/((1 - 2nu) H) = E(1-nu)/((1+nu)(1-2nu)H);
 *   - c(d) decays exponentially for d >> H (c^ is an even analytic function of |q|) and turns
 *     NEGATIVE at d of order H (surface heave): c pi d = -0.1257 at d = H, nu = 1/2 (DISCRETE.md's
 *     "-0.12 at d = H = 10b" is the disc-averaged form, -0.1204); it is negative at d = 3H even for
 *     nu = 0 (-0.0053). Do not rely on C_jk >= 0: C is not an M-matrix on a layer. The continuous
 *     kernel is positive definite (c^ > 0); that the lattice matrix with diagonal c0 is positive
 *     definite is not checked here.
 *   - beyond rho = SETAE_LAYER_RHO_CUT the kernel is returned as exactly 0. The slowest decay of the
 *     nu sampled (0 ... 1/2) is nu = 1/2, like e^{-0.739 rho} (the pole of K at x = i y, y = cos y):
 *     c pi d = -3.6e-10 at rho = 30 and 3.5e-16 at rho = 50, the level of the quadrature noise.
 * Cost: one layer value takes ~0.1 ms (rho << 1) to ~2 ms (rho near the cut), as the integral is
 * taken in pieces of half a J0 period; the table below interpolates when that would add up.
 *
 * Status codes are those of setae/error.h. A GSL quadrature that does not converge gives
 * SETAE_ERR_SOLVER (the list has no quadrature code; "numerical solve failed"). */
#ifndef SETAE_LATTICE_H
#define SETAE_LATTICE_H

#include <stddef.h>

#include "setae/scene.h" /* setae_lattice, setae_fibril_array */

#ifdef __cplusplus
extern "C" {
#endif

/* The most sites a patch may hold. setae_lattice_create refuses a larger patch up front, from the
 * estimate pi radius^2 / A_e (and then from the exact count), before allocating anything: about
 * 32 bytes per site here (i, j, x, y), far more per pillar in an engine: 2e7 sites is 640 MB here. */
#define SETAE_LATTICE_N_MAX 20000000

/* Layer kernel: H c(d) is returned as 0 for d/H > SETAE_LAYER_RHO_CUT (see above). */
#define SETAE_LAYER_RHO_CUT 50.0

/* ---- lattice sites ---------------------------------------------------------------------------- */

/* The pillar sites of one patch. */
typedef struct setae_lattice_sites setae_lattice_sites;

/* pi radius^2 / A_e: the estimated number of sites of a patch [dimensionless], for messages such as
 * "the patch would need N pillars". NaN for a lattice type that is not known; +inf when the ratio
 * overflows. No validation beyond that (non-finite or non-positive inputs give what they give). */
double setae_lattice_count_estimate(setae_lattice type, double spacing, double radius);

/* Creates the sites of the patch |x| <= radius on a lattice of the given type and spacing
 * [length, any consistent unit], ordered by j ascending, then i ascending.
 * Errors (nothing allocated, *out untouched): SETAE_ERR_INVALID for a NULL out, an unknown type,
 * spacing or radius not finite or <= 0, or a patch whose estimate or exact count exceeds
 * SETAE_LATTICE_N_MAX; SETAE_ERR_NOMEM if an allocation fails. On success *out is owned by the
 * caller and must be released with setae_lattice_free. */
int setae_lattice_create(setae_lattice type, double spacing, double radius,
                         setae_lattice_sites **out);

/* Accepts NULL and *L == NULL; sets *L to NULL. */
void setae_lattice_free(setae_lattice_sites **L);

/* The patch of radius around the lattice site nearest (xc, yc): the sites (i0 + i, j0 + j) of the
 * lattice itself, (i, j) those of setae_lattice_create's patch and (i0, j0) the nearest site, at
 * their own positions (so the index offsets, hence the compliance, are those of the centred
 * patch, and the bounds are those moved by (i0, j0)). Errors as setae_lattice_create, and
 * SETAE_ERR_INVALID for a centre not finite or farther than SETAE_LATTICE_CENTRE_MAX spacings
 * from the origin (the positions must keep their digits: rounding DBL_EPSILON |x_c| <= 2.2e-10 s). */
#define SETAE_LATTICE_CENTRE_MAX 1e6
int setae_lattice_create_around(setae_lattice type, double spacing, double radius, double xc,
                                double yc, setae_lattice_sites **out);

/* A rectangular sample of nx x ny sites (issue 20, [foundation] patch = rectangle): ny rows of nx
 * sites. Square: rows and columns aligned, the sites (k - (nx-1)/2, t - (ny-1)/2) s,
 * k < nx, t < ny. Hexagonal: rows t at y = (t - (ny-1)/2) s sqrt(3)/2, the odd rows (odd index j)
 * shifted by s/2 along x, as a lab array of rows; the x positions then have their centroid at 0.
 * The positions are the lattice's own moved by one constant vector so that the centroid of the
 * sites is the origin (for an even count no site sits at the origin); the index pairs (i, j) are
 * those of the lattice (x = (i + j/2) s on the hexagonal one, up to that vector), so the
 * compliance of two sites is that of their index difference and the FFT product runs on the index
 * box (on the square lattice exactly the rectangle; on the hexagonal one a parallelogram's box of
 * (nx + ny/2) x ny). setae_lattice_radius is the largest |x| of a site (s/2 for a single site). Errors: SETAE_ERR_INVALID
 * for a NULL out, an unknown type, spacing not finite and > 0, nx or ny < 1 or nx ny >
 * SETAE_LATTICE_N_MAX; SETAE_ERR_NOMEM. */
int setae_lattice_create_rect(setae_lattice type, double spacing, long nx, long ny,
                              setae_lattice_sites **out);

setae_lattice setae_lattice_type(const setae_lattice_sites *L);
double setae_lattice_spacing(const setae_lattice_sites *L);
double setae_lattice_radius(const setae_lattice_sites *L);
double setae_lattice_cell_area(const setae_lattice_sites *L); /* A_e [length^2] */

/* Number of sites N >= 1. */
size_t setae_lattice_n(const setae_lattice_sites *L);

/* Arrays of length N owned by the lattice: the index pair (i, j) and the position (x, y) [length]
 * of every site, in site order. */
const long *setae_lattice_i(const setae_lattice_sites *L);
const long *setae_lattice_j(const setae_lattice_sites *L);
const double *setae_lattice_x(const setae_lattice_sites *L);
const double *setae_lattice_y(const setae_lattice_sites *L);

/* Site k < N: its index pair and its position. SETAE_ERR_INVALID for k >= N or a NULL pointer
 * (outputs untouched). */
int setae_lattice_site(const setae_lattice_sites *L, size_t k, long *i, long *j, double *x,
                       double *y);

/* The index bounding box of the sites: imin <= i <= imax, jmin <= j <= jmax for every site (and
 * each bound is reached). imin = -imax and jmin = -jmax by the symmetry of the patch (the patch of
 * setae_lattice_create_around: those moved by its centre's index pair; a rectangle's are not
 * symmetric in general). */
void setae_lattice_bounds(const setae_lattice_sites *L, long *imin, long *imax, long *jmin,
                          long *jmax);

/* Centre distance of two sites whose indices differ by (di, dj) [length]:
 *   square d^2 = s^2 (di^2 + dj^2), hexagonal d^2 = s^2 (di^2 + di dj + dj^2). */
double setae_lattice_distance(setae_lattice type, double spacing, long di, long dj);

/* Issue 20: explicit sites ([foundation] sites = FILE.csv): n sites at (x[k], y[k]) [length], in
 * that order, |x|, |y| <= SETAE_LATTICE_CENTRE_MAX spacings. *on_lattice = 1 when every site lies
 * within tol spacings (0 <= tol < 1/2) of the lattice of the given type and spacing anchored at
 * site 0 (any translate of the lattice: a sample is placed anywhere); the index pairs (i, j) are
 * then the sites' lattice indices (site 0 at (0, 0)) and the compliance of two sites is that of
 * their index difference. Off the lattice (*on_lattice = 0) the pairs are those of the nearest
 * lattice points and may repeat. The positions are kept as given; the radius is the largest
 * distance from the sites' centroid. Distinctness is the caller's check. SETAE_ERR_INVALID for
 * NULL, an unknown type, spacing not finite and > 0, n = 0 or > SETAE_LATTICE_N_MAX, a
 * coordinate out of range, tol out of range; SETAE_ERR_NOMEM. */
int setae_lattice_create_sites(setae_lattice type, double spacing, size_t n, const double x[],
                               const double y[], double tol, setae_lattice_sites **out,
                               int *on_lattice);

/* Issue 20: the first site closer than dmin to an earlier one. Returns 1 with *k the later site's
 * index and *l the earlier one's (the first k in order that has one: a file's first bad line),
 * 0 when every pair is at least dmin apart (dmin >= 0 finite), SETAE_ERR_NOMEM, or
 * SETAE_ERR_INVALID for NULL or a non-finite coordinate. O(n) expected (a grid of cells dmin
 * wide, each holding a bounded number of sites once they are dmin apart). */
int setae_lattice_sites_close(size_t n, const double x[], const double y[], double dmin,
                              size_t *k, size_t *l);

/* ---- compliance coefficients (per unit E_inf*, [1/length]) ------------------------------------- */

/* setae_backing and setae_backing_spec are declared in setae/scene.h. */

/* c0 = 1/lambda_f + 1/lambda_s [1/length] (eq. 19), lambda_f = pi b^2 (1 - nu^2)/l (eq. 11),
 * lambda_s = f->lambda_s or 2b when that is NaN (eq. 12). Uses b, l, nu and lambda_s only (not
 * E_inf, spacing, lattice). SETAE_ERR_INVALID for NULL, b or l not finite and > 0, nu outside
 * [0, 1/2], lambda_s neither NaN nor finite and > 0. */
int setae_compliance_c0(const setae_fibril_array *f, double *c0);

/* Half-space point-load kernel 1/(pi d) [1/length], d > 0 (NaN otherwise). */
double setae_compliance_halfspace(double d);

/* K(x) of the layer (dimensionless, x = xi H >= 0), evaluated without cancellation: near 0 as
 * (2 kappa (sinh 2x - 2x) + 8 (1 - 2nu) x)/(4 kappa sinh^2 x + (kappa + 1)^2 + 4x^2), so that
 * K ~ x (1 - 2nu)/(2 (1 - nu)^2) and, at nu = 1/2, K ~ 2x^3/3 keep full relative accuracy;
 * for larger x as 1 - (1 - K) with the e^{-2x}-scaled form (no overflow for any x).
 * NaN for x < 0, a non-finite x or nu outside [0, 1/2]. */
double setae_compliance_layer_K(double x, double nu);
/* 1 - K(x), from the cancellation-free form above (same domain). */
double setae_compliance_layer_one_minus_K(double x, double nu);

/* A0 = int_0^inf (1 - K(x)) dx (dimensionless), the thick-layer correction of a flat punch,
 * delta = P/(2 E* b) [1 - (2 A0/pi)(b/H) + ...]. SETAE_ERR_INVALID for nu outside [0, 1/2],
 * SETAE_ERR_SOLVER if the quadrature fails. */
int setae_compliance_layer_A0(double nu, double *A0);

/* H c = g(rho) (dimensionless) as a function of rho = d/H > 0, nu in [0, 1/2]. */
int setae_compliance_layer_scaled(double rho, double nu, double *Hc);

/* c(d) [1/length] for d > 0, H > 0 in the same length unit: c = g(d/H)/H. */
int setae_compliance_layer(double d, double H, double nu, double *c);

/* The off-diagonal kernel of a backing at centre distance d > 0 [1/length]. SETAE_ERR_INVALID for
 * NULL, d not finite and > 0, an unknown type, or (layer) H not finite and > 0, nu outside [0, 1/2].*/
int setae_compliance_offdiag(const setae_backing_spec *bk, double d, double *c);

/* Issue 20: setae_compliance_offdiag at m distances d[k] > 0 into c[k] (c may equal d), for sites
 * off a lattice; a layer kernel from the Chebyshev series of setae_lattice_compliance_table when
 * m > 1000. The same errors as setae_compliance_offdiag (NULL arrays with m > 0 invalid). */
int setae_compliance_offdiag_array(const setae_backing_spec *bk, size_t m, const double d[],
                                   double c[]);

/* The kernel on the index grid, what a Toeplitz (FFT) product needs:
 *   C[(dj + dj_max) (2 di_max + 1) + (di + di_max)] = C(di, dj),  |di| <= di_max, |dj| <= dj_max,
 * with C(0, 0) = c0 and C(di, dj) = offdiag(d(di, dj)) otherwise, d from setae_lattice_distance
 * on L's lattice type and spacing. C(di, dj) = C(-di, -dj) exactly. The full difference range of
 * L is di_max = imax - imin, dj_max = jmax - jmin. The caller owns C, which must hold
 * (2 di_max + 1)(2 dj_max + 1) doubles. A layer kernel is computed once per distinct distance;
 * when more than 1000 distinct distances lie inside the cut, from Chebyshev series (order 30) of
 * the remainder R(rho) = int (1 - K) J0(rho x) dx on the panels [k, k+1] of rho, built from direct
 * values on first use (error ~1e-14 of 1/(pi d), tests/test_lattice.c).
 * Errors: SETAE_ERR_INVALID for NULL pointers, c0 not finite and > 0, negative di_max or dj_max,
 * a size that overflows, or an invalid backing; SETAE_ERR_NOMEM, SETAE_ERR_SOLVER (C then holds
 * no meaningful values). */
int setae_lattice_compliance_table(const setae_lattice_sites *L, double c0,
                                   const setae_backing_spec *bk, long di_max, long dj_max,
                                   double *C);

#ifdef __cplusplus
}
#endif
#endif
