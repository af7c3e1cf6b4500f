/* setae/scene.h: a scene = material + foundation + punch + protocol + adhesion law + output.
 *
 * Foundation (eq. 1): p(x,t) = k_inf * integral_0^t Psi(t - tau) dw(x,tau)/dtau dtau, a viscoelastic
 * Winkler foundation with relaxed stiffness k_inf [pressure/length]. The homogenized fibrillar
 * surface of Section 4 is the same foundation with k_inf = E_inf* / c0bar (eq. 23).
 * Control: under displacement control delta0(t) is given; under force control Q(t) is given and
 * delta0(t) is an unknown (step-hold-retract under force control retracts at speed V under
 * displacement control after t_hold, Section 4.2.2). Force-controlled unloading (a force table
 * that decreases) is supported with law none only, and stops at Q = 0 (full detachment).
 * Punch (eq. 2, 24): paraboloid of radius R, w(r,t) = delta0(t) - r^2/(2R) H(t).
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

typedef enum { SETAE_FOUNDATION_WINKLER = 0, SETAE_FOUNDATION_FIBRILLAR = 1 } setae_foundation_type;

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
int setae_scene_set_protocol(setae_scene *s, const setae_protocol *p);
int setae_scene_set_adhesion_none(setae_scene *s);
int setae_scene_set_adhesion_slp(setae_scene *s, double dl_max);      /* dl_max >= 0 [length] */
int setae_scene_set_adhesion_pc(setae_scene *s, double p_c);          /* p_c > 0 [pressure] */
/* Schapery with the critical pressure p_c > 0 [pressure] of eq. 63 ... */
int setae_scene_set_adhesion_schapery(setae_scene *s, double p_c);
/* ... or with Gc > 0 [energy/area], b > 0 [length], chi > 0 [length^2]: p_c = sqrt(b E_inf Gc/chi).
 * Needs the fibrillar foundation (for E_inf), set before this call. */
int setae_scene_set_adhesion_schapery_gc(setae_scene *s, double Gc, double b, double chi);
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
double setae_scene_k_inf(const setae_scene *s);
/* SETAE_ERR_STATE unless the foundation is fibrillar. */
int setae_scene_fibrillar(const setae_scene *s, setae_fibrillar_derived *out);
double setae_scene_R(const setae_scene *s);
setae_adhesion_law setae_scene_adhesion(const setae_scene *s);
double setae_scene_dl_max(const setae_scene *s);
double setae_scene_p_c(const setae_scene *s); /* pc and schapery laws, NaN otherwise */
size_t setae_scene_output_n(const setae_scene *s);
double setae_scene_t_stop(const setae_scene *s);
double setae_scene_rtol(const setae_scene *s);

/* SETAE_OK when every required part is set and the parts can be combined; otherwise a status and
 * a one-line reason in msg (msg may be NULL). */
int setae_scene_check(const setae_scene *s, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif
#endif
