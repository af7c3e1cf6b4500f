/* setae/scene.h: a scene = material + foundation + punch + protocol + adhesion law + output.
 *
 * Foundation (eq. 1): p(x,t) = k_inf * integral_0^t Psi(t - tau) dw(x,tau)/dtau dtau, a viscoelastic
 * Winkler foundation with relaxed stiffness k_inf [pressure/length]. The homogenized fibrillar
 * surface of Section 4 is the same foundation with k_inf = E_inf* / c0bar (eq. 23).
 * Control: under displacement control delta0(t) is given; under force control Q(t) is given and
 * delta0(t) is an unknown (step-hold-retract under force control retracts at speed V under
 * displacement control after t_hold, Section 4.2.2). Force-controlled unloading (a force table
 * that decreases) is supported with law none only, and stops at Q = 0 (full detachment), in the
 * homogenized model; the discrete array (below) takes any law and any protocol.
 * Punch (eq. 2, 24): paraboloid of radius R, w(r,t) = delta0(t) - r^2/(2R) H(t); the discrete
 * array takes the other shapes of setae_punch too.
 * Adhesion laws used on unloading (loading is always non-adhesive, p(a,t) = 0 / w(a,t) = 0):
 *   none : non-adhesive unloading, p(a,t) = 0 at the receding edge;
 *   slp  : Shrimali-Lopez-Pamies maximum elongation, delta0(t) - a^2/(2R) = -dl_max (eq. 5);
 *   pc   : the quasi-static critical pressure, p(a,t) = -p_c (eq. 63);
 *   schapery : Phi(0) p(a,t)^2 + int_{t0}^t Phi'(t - tau) p(a,tau)^2 dtau = p_c^2 (eq. 59, with
 *          Phi normalized so that Phi(inf) = 1), p_c^2 = b E_inf Gc / chi (eq. 63). chi has the
 *          dimension of an AREA (eqs. 50-52 give chi = A_e^2 / (8 pi b^2) for flat-ended
 *          cylindrical pillars); the paper calls it dimensionless, see validation/ERRATA.md.
 * A scene owns deep copies of everything set into it. */
#ifndef SETAE_SCENE_H
#define SETAE_SCENE_H

#include <stddef.h>

#include "setae/material.h"
#include "setae/protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The scale range of every dimensional input (lengths, times, stiffnesses, moduli, speeds,
 * forces, pressures, energies): a value is 0 where zero is allowed, or has a magnitude in
 * [SETAE_SCALE_MIN, SETAE_SCALE_MAX]. Products of up to five such values stay inside the range of
 * double, so no derived scale (a^2 = 2 R delta0, Q ~ k_inf R delta0^2, p_c^2, ...) overflows or
 * underflows. Physical data in any consistent unit system lie far inside it; rescale the units
 * of a scene that does not. The dimensionless inputs have matching limits: Prony weights g in
 * [0, SETAE_SCALE_MAX] with sum g <= SETAE_SCALE_MAX (so rho = 1/(1 + sum g) >= SETAE_SCALE_MIN),
 * the standard solid's rho in [SETAE_SCALE_MIN, 1), relaxation times tau in the scale range
 * (setae_material_create_prony / _standard_solid refuse anything else with SETAE_ERR_INVALID). */
#define SETAE_SCALE_MIN 1e-60
#define SETAE_SCALE_MAX 1e60

/* The longest line of a scene file, in bytes, not counting its line end (LF or CR LF). A longer
 * line is an error at that line, as is a NUL byte or a control character other than tab. */
#define SETAE_SCENE_LINE_MAX 199

typedef enum {
  SETAE_ADHESION_NONE = 0,
  SETAE_ADHESION_SLP = 1,
  SETAE_ADHESION_PC = 2,      /* quasi-static critical pressure, p(a,t) = -p_c (eq. 63) */
  SETAE_ADHESION_SCHAPERY = 3 /* Schapery's viscoelastic criterion at the edge (eqs. 53, 58-59) */
} setae_adhesion_law;

typedef enum {
  SETAE_FOUNDATION_WINKLER = 0,
  SETAE_FOUNDATION_FIBRILLAR = 1,
  SETAE_FOUNDATION_DISCRETE = 2 /* the pillar-by-pillar array of eq. 19 (setae/discrete.h) */
} setae_foundation_type;

typedef enum { SETAE_LATTICE_SQUARE = 0, SETAE_LATTICE_HEXAGONAL = 1 } setae_lattice;

/* A micropillar array on a substrate of the same material (Sections 3-4):
 *   lambda_f = pi b^2 (1 - nu^2) / l         pillar stiffness coefficient [length] (eq. 11)
 *   lambda_s = 2 b                           substrate coefficient [length] (eq. 12), from the
 *                                            flat-ended cylindrical punch of radius b on an
 *                                            elastic half-space, P = 2 E* b delta (Sneddon),
 *                                            unless given explicitly
 *   c0 = 1/lambda_f + 1/lambda_s             [1/length] (eq. 19)
 *   A_e = spacing^2 (square), (sqrt(3)/2) spacing^2 (hexagonal)   cell area [length^2]
 *   c0bar = c0 A_e                           [length] (eq. 23)
 *   k_inf = E_inf / c0bar                    [pressure/length], the Winkler-equivalent stiffness.
 * E_inf is the relaxed reduced modulus E_inf* = E_inf/(1 - nu^2) [pressure]. */
typedef struct {
  double E_inf;    /* > 0 */
  double nu;       /* in [0, 0.5] */
  double b;        /* pillar radius > 0 */
  double l;        /* pillar height > 0 */
  double spacing;  /* centre distance > 2b */
  setae_lattice lattice;
  double lambda_s; /* NaN: 2b */
} setae_fibril_array;

/* lambda_s / b of the two named choices of the pillar's own backing term (issue 20; scene files:
 * lambda_s = punch | uniform): Sneddon's rigid flat punch, P = 2 E* b delta (the default, 2), and
 * the mean displacement under a uniform pressure on the disc, mean w = 16 P / (3 pi^2 E* b)
 * (3 pi^2/16 = 1.85055, Bettscheider et al., JMPS 2021). */
#define SETAE_LAMBDA_S_PUNCH 2.0
#define SETAE_LAMBDA_S_UNIFORM 1.8505508252042546 /* 3 pi^2 / 16 */

/* The backing layer of a discrete array (setae/lattice.h gives the kernels):
 *   none      : C_jk = 0 (the paper's Section 4 assumption);
 *   halfspace : C_jk = 1/(pi d_jk), the Boussinesq point load;
 *   layer     : a layer of thickness H bonded to a rigid base, the same nu as the pillars. */
typedef enum {
  SETAE_BACKING_NONE = 0,
  SETAE_BACKING_HALFSPACE = 1,
  SETAE_BACKING_LAYER = 2
} setae_backing;

typedef struct {
  setae_backing type;
  double H;  /* layer thickness > 0 [length]; layer only (NaN otherwise) */
  double nu; /* Poisson ratio in [0, 1/2]; layer only (the same nu as the pillars) */
} setae_backing_spec;

/* The discrete pillar array (eq. 19): the pillars of `array` at the lattice sites inside the
 * patch |x| <= radius (setae/lattice.h), coupled through the backing layer. radius = NaN: the
 * engine chooses a patch that covers the largest contact with a stated margin (setae/discrete.h).
 * backing.nu is ignored on input (the array's nu is used). */
typedef struct {
  setae_fibril_array array;
  setae_backing_spec backing;
  double radius; /* > 0 [length], or NaN */
} setae_discrete_array;

/* The punch profile f (eq. 2 for the sphere): the punch surface is z = delta0(t) - f(x - x_p),
 * x_p = (x0, y0) the centre offset (0 by default; the homogenized engine needs 0). With
 * r = |x - x_p|:
 *   sphere : f = r^2/(2R)
 *   flat   : f = 0 for r <= radius_p, no contact outside (f = +inf)
 *   cone   : f = r cot(half_angle), 0 < half_angle < pi/2
 *   power  : f = r^n/(n R^(n-1)), n > 0 (n = 2 is the sphere)
 * Unused fields are NaN. */
typedef enum {
  SETAE_PUNCH_SPHERE = 0,
  SETAE_PUNCH_FLAT = 1,
  SETAE_PUNCH_CONE = 2,
  SETAE_PUNCH_POWER = 3
} setae_punch_shape;

typedef struct {
  setae_punch_shape shape;
  double R;          /* sphere, power [length] */
  double radius_p;   /* flat [length] */
  double half_angle; /* cone [rad] */
  double n;          /* power [dimensionless] */
  double x0, y0;     /* centre offset [length] */
} setae_punch;

/* f(x - x_p) of the punch at the point (x, y) [length]: >= 0, +inf where a flat punch has no
 * surface. NaN for a NULL punch or an unknown shape. */
double setae_punch_profile(const setae_punch *p, double x, double y);

/* The largest r = |x - x_p| with f <= depth (depth >= 0): sqrt(2 R depth), radius_p,
 * depth tan(half_angle), (n R^(n-1) depth)^(1/n). NaN for NULL or an unknown shape. */
double setae_punch_reach(const setae_punch *p, double depth);

typedef struct {
  double lambda_f, lambda_s, c0, A_e, c0bar, k_inf, E_inf;
  int from_geometry; /* 0 when c0bar was given directly */
} setae_fibrillar_derived;

typedef struct setae_scene setae_scene;

int setae_scene_create(setae_scene **out);
void setae_scene_free(setae_scene **s);

/* Each setter validates its arguments (SETAE_ERR_INVALID) and copies what it is given; a refused
 * call changes nothing. Every dimensional argument must be in the scale range above (0 only where
 * stated), and so must the derived k_inf and p_c. */
int setae_scene_set_material(setae_scene *s, const setae_material *m);
int setae_scene_set_winkler(setae_scene *s, double k_inf);            /* k_inf > 0 [p/length] */
/* Homogenized fibrillar surface from the pillar geometry, or from c0bar [length] directly. */
int setae_scene_set_fibrillar(setae_scene *s, const setae_fibril_array *f);
int setae_scene_set_fibrillar_c0bar(setae_scene *s, double E_inf, double c0bar);
int setae_scene_set_sphere(setae_scene *s, double R);                 /* R > 0 [length] */
/* Any punch of the list above (setae_scene_set_sphere(s, R) is the sphere at the origin). Each
 * used field must be finite and in range (R, radius_p > 0 in the scale range; 0 < half_angle <
 * pi/2; n > 0 and finite; x0, y0 finite, 0 or in the scale range); unused fields are ignored. */
int setae_scene_set_punch(setae_scene *s, const setae_punch *p);
/* Misalignment (issue 20): the punch face's slopes tilt_x, tilt_y [dimensionless]. The profile
 * of every shape gains -(tilt_x (x - x0) + tilt_y (y - y0)): delta0 stays the approach at the punch
 * centre, and tilt_x > 0 brings the face nearer the pillars at larger x. The pillars are vertical
 * springs whose tips meet the face: a small-slope model (tan = sin to 0.5 %, the face's normal
 * within 0.5 % of vertical at |tilt| = 0.1), so |tilt| <= SETAE_PUNCH_TILT_MAX. A pillar whose
 * f_j is below delta0(0+) is pressed at 0+, as by a step. The discrete foundation only (the
 * homogenized model refuses a tilt). Default 0, 0; setae_scene_set_punch keeps the tilt.
 * SETAE_ERR_INVALID for NULL, a tilt not finite or above the bound. */
#define SETAE_PUNCH_TILT_MAX 0.1
int setae_scene_set_punch_tilt(setae_scene *s, double tilt_x, double tilt_y);
int setae_scene_punch_tilt(const setae_scene *s, double *tilt_x, double *tilt_y);

/* The discrete array: array as for setae_scene_set_fibrillar (spacing > 2b), backing.type known,
 * H > 0 in the scale range for a layer, radius NaN or > 0 in the scale range. */
int setae_scene_set_discrete(setae_scene *s, const setae_discrete_array *d);
/* The patch of a discrete array (issue 20): the disc |x| <= radius of setae_discrete_array, or a
 * rectangular sample of nx x ny pillars centred on the origin (setae/lattice.h,
 * setae_lattice_create_rect), the finite array of an experiment. set after
 * setae_scene_set_discrete (which makes the patch a disc again): nx, ny >= 1, nx ny <= 2e7
 * (SETAE_LATTICE_N_MAX); SETAE_ERR_STATE unless the foundation is discrete, SETAE_ERR_INVALID
 * otherwise. For a rectangle, setae_scene_discrete gives radius = sqrt(nx ny A_e / pi), the disc
 * of the same area (so the engine's count estimate pi radius^2 / A_e is nx ny).
 * setae_scene_rectangle: SETAE_OK and the counts for a rectangle, SETAE_ERR_STATE for a disc (or
 * no discrete foundation), SETAE_ERR_INVALID for NULL. */
int setae_scene_set_rectangle(setae_scene *s, long nx, long ny);
int setae_scene_rectangle(const setae_scene *s, long *nx, long *ny);
/* Issue 20: explicit pillar sites ([foundation] sites = FILE.csv), set after
 * setae_scene_set_discrete (which, like setae_scene_set_rectangle, removes them): n >= 1 sites
 * (at most SETAE_LATTICE_N_MAX) at (x[k], y[k]) [length], |x|, |y| <= SETAE_LATTICE_CENTRE_MAX
 * spacings, no two closer than 2b (b the pillar radius). c0 (NULL: the array's c0 for every
 * pillar) is each pillar's own compliance per unit E_inf* [1/length], the c0 of
 * setae_compliance_c0, in the scale range; strength (NULL: the law's constant for every pillar)
 * is each pillar's strength in the unit of the law's constant: the critical force P_c [force]
 * (laws pc and schapery) or dl_max [length] (slp), in the scale range. The arrays are copied.
 * The sites replace the disc or rectangle; setae_scene_discrete then gives radius =
 * sqrt(n A_e / pi) (the count estimate is n). SETAE_ERR_STATE unless the foundation is discrete,
 * SETAE_ERR_INVALID otherwise, SETAE_ERR_NOMEM. setae_scene_sites: SETAE_OK and the arrays
 * (owned by the scene; any out pointer but n may be NULL), SETAE_ERR_STATE when the scene has no
 * sites, SETAE_ERR_INVALID for NULL. */
int setae_scene_set_sites(setae_scene *s, size_t n, const double x[], const double y[],
                          const double c0[], const double strength[]);
int setae_scene_sites(const setae_scene *s, size_t *n, const double **x, const double **y,
                      const double **c0, const double **strength);

int setae_scene_set_protocol(setae_scene *s, const setae_protocol *p);
int setae_scene_set_adhesion_none(setae_scene *s);
int setae_scene_set_adhesion_slp(setae_scene *s, double dl_max);      /* dl_max >= 0 [length] */
int setae_scene_set_adhesion_pc(setae_scene *s, double p_c);          /* p_c > 0 [pressure] */
/* Schapery with the critical pressure p_c > 0 [pressure] of eq. 63 ... */
int setae_scene_set_adhesion_schapery(setae_scene *s, double p_c);
/* ... or with Gc > 0 [energy/area], b > 0 [length], chi > 0 [length^2]: p_c = sqrt(b E_inf Gc/chi).
 * Needs the fibrillar foundation (for E_inf), set before this call. */
int setae_scene_set_adhesion_schapery_gc(setae_scene *s, double Gc, double b, double chi);
/* The discrete array's pillar-force forms of the pc and schapery laws: the critical pillar force
 * P_c > 0 [force] itself (the pressure forms above give P_c = p_c A_e there). For schapery on a
 * discrete array with G_c > 0 [energy/area] (Kendall's flat pillar): P_c = sqrt(8 pi E_inf* G_c
 * b^3), b the pillar radius; needs the discrete foundation, set before the call. */
int setae_scene_set_adhesion_pc_force(setae_scene *s, double P_c);
int setae_scene_set_adhesion_schapery_force(setae_scene *s, double P_c);
int setae_scene_set_adhesion_schapery_kendall(setae_scene *s, double G_c);
/* Strength statistics of the discrete array (issue 20): the strength of pillar j is the law's
 * scale (P_c of laws pc and schapery, i.e. p_c A_e, the given P_c or Kendall's; dl_max of slp)
 * times an independent sample s_j > 0 of a dimensionless law:
 *   UNIFORM    s_j = 1 (every pillar equal; the default; no shape, no seed);
 *   WEIBULL    P(s <= x) = 1 - exp(-x^m), scale 1 (mean Gamma(1 + 1/m)), shape = m > 0;
 *   LOGNORMAL  mean 1, coefficient of variation shape = cv >= 0 (ln s normal, sigma^2 =
 *              ln(1 + cv^2), mean -sigma^2/2);
 *   NORMAL     1 + cv Z, Z standard normal, cv >= 0, truncated at s > 0 by redrawing (the mean
 *              and cv are those of the untruncated normal: the truncation removes the mass
 *              Phi(-1/cv), 4.3e-4 at cv = 0.3).
 * seed <= SETAE_STRENGTH_SEED_MAX. The sample of the pillar at lattice index (i, j) comes from
 * GSL's mt19937 seeded by a function of (seed, i, j) only (src/lib/discrete/problem.c), so the
 * array is the same whatever the patch, the thread or the MPI rank that builds it. Needs the
 * discrete foundation and a law with a scale (setae_scene_check). SETAE_ERR_INVALID for NULL, an
 * unknown law, a shape out of range (m not finite or <= 0; cv not finite or < 0) or a seed
 * above the bound. setae_scene_strength gives the law, its shape (NaN for UNIFORM) and seed. */
typedef enum {
  SETAE_STRENGTH_UNIFORM = 0,
  SETAE_STRENGTH_WEIBULL = 1,
  SETAE_STRENGTH_LOGNORMAL = 2,
  SETAE_STRENGTH_NORMAL = 3
} setae_strength_law;
#define SETAE_STRENGTH_SEED_MAX 4294967295.0
int setae_scene_set_strength(setae_scene *s, setae_strength_law law, double shape,
                             unsigned long seed);
setae_strength_law setae_scene_strength(const setae_scene *s, double *shape,
                                        unsigned long *seed);
/* The name of a strength law ("uniform", "weibull", "lognormal", "normal"; "unknown"). */
const char *setae_strength_law_name(setae_strength_law law);
/* The most output times a scene may ask for: a run keeps every row in memory (about 40 bytes
 * each) and writes them all, so a larger n is refused up front rather than failing late. */
#define SETAE_OUTPUT_N_MAX 1000000

/* 2 <= n <= SETAE_OUTPUT_N_MAX equally spaced output times on [0, t_last]; t_stop caps the run
 * (NaN: no cap), t_stop in [SETAE_SCALE_MIN, SETAE_SCALE_MAX] [time]. */
int setae_scene_set_output(setae_scene *s, size_t n, double t_stop);
/* Relative tolerance of the time integrator, 1e-14 <= rtol <= 1e-2 (default 1e-8). */
int setae_scene_set_rtol(setae_scene *s, double rtol);

/* Getters (NULL / NaN when not set). */
const setae_material *setae_scene_material(const setae_scene *s);
const setae_protocol *setae_scene_protocol(const setae_scene *s);
setae_foundation_type setae_scene_foundation(const setae_scene *s);
/* The relaxed Winkler stiffness [pressure/length]; for a discrete array its homogenized
 * equivalent E_inf / c0bar (eq. 23), for reference only (the discrete engine does not use it). */
double setae_scene_k_inf(const setae_scene *s);
/* The punch (a sphere set by setae_scene_set_sphere comes back as shape sphere, x0 = y0 = 0;
 * unused fields NaN). SETAE_ERR_STATE when no punch is set, SETAE_ERR_INVALID for NULL. */
int setae_scene_punch(const setae_scene *s, setae_punch *out);
/* SETAE_ERR_STATE unless the foundation is discrete. backing.H and backing.nu come back NaN
 * unless the backing is a layer (then nu is the array's). */
int setae_scene_discrete(const setae_scene *s, setae_discrete_array *out);
/* The critical pillar force of the pc and schapery laws on a discrete array [force]: P_c as
 * given, p_c A_e, or Kendall's sqrt(8 pi E_inf* G_c b^3); NaN for other laws or foundations.
 * Computed from the foundation set now (a law set before the array follows it); setae_scene_check
 * refuses a discrete scene whose P_c is outside the scale range. */
double setae_scene_P_c(const setae_scene *s);
/* SETAE_ERR_STATE unless the foundation is fibrillar. */
int setae_scene_fibrillar(const setae_scene *s, setae_fibrillar_derived *out);
double setae_scene_R(const setae_scene *s); /* R of a sphere or power punch, NaN otherwise */
setae_adhesion_law setae_scene_adhesion(const setae_scene *s);
double setae_scene_dl_max(const setae_scene *s);
/* The critical pressure of the pc and schapery laws when given as a pressure (or, for schapery,
 * from Gc, b and chi); NaN for other laws and for the pillar-force forms (P_c, Kendall's G_c). */
double setae_scene_p_c(const setae_scene *s);
size_t setae_scene_output_n(const setae_scene *s);
double setae_scene_t_stop(const setae_scene *s);
double setae_scene_rtol(const setae_scene *s);

/* SETAE_OK when every required part is set and the parts can be combined; otherwise a status and
 * a one-line reason in msg (msg may be NULL). Every scene: material, foundation, punch and
 * protocol set; delta0(0+) >= 0 and a force table starting at Q >= 0; t_stop where the protocol
 * has no end (step-hold-retract excepted).
 * Winkler and fibrillar (the homogenized model) also need: a sphere at the origin
 * (SETAE_ERR_UNSUPPORTED otherwise), a law given by the pressure p_c (not P_c or Kendall's G_c),
 * a protocol that loads and then unloads (SETAE_ERR_UNSUPPORTED), and law none with a force table
 * that unloads (SETAE_ERR_UNSUPPORTED).
 * Discrete: any punch, any protocol (reloading; force-controlled unloading with any law); the
 * critical pillar force P_c in the scale range, and no Gc, b, chi form of Schapery's law. */
int setae_scene_check(const setae_scene *s, char *msg, size_t msglen);

/* issue 21: the names of a scene's units ([units] length, force, time of a scene file), for the
 * outputs' labels only: the engines are unit-free and every number stays as set. Each name is
 * 1 to 15 printable ASCII characters; NULL for all three clears them (consistent, unnamed units,
 * the default). setae_scene_units returns 1 and the names when they are set, 0 (and NULLs) when
 * the units are unnamed. */
int setae_scene_set_units(setae_scene *s, const char *length, const char *force, const char *time);
int setae_scene_units(const setae_scene *s, const char **length, const char **force,
                      const char **time);

/* issue 23: a deep copy of s (the Python binding copies a scene per run and per sweep point);
 * NULL for NULL or on allocation failure. The caller frees it (setae_scene_free). Copying one
 * scene from several threads at once is safe (it is only read). */
setae_scene *setae_scene_clone(const setae_scene *s);

#ifdef __cplusplus
}
#endif
#endif
