/* scene_reader.h: private to the scene-file reader (io/scene_*.c): the sections and keys, the
 * loader state with each raw value's lines, the validated values, and the helpers every section
 * reader shares (error reporting, numbers in a range, lists, choices, required and forbidden
 * keys). The file walk is scene_read.c; each section has its own scene_<section>.c. */
#ifndef SETAE_SCENE_READER_H
#define SETAE_SCENE_READER_H

#include <stddef.h>
#include <stdio.h>

#include "setae/io.h"
#include "setae/scene.h"

#if defined(__GNUC__)
#define SETAE_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define SETAE_PRINTF(f, a)
#endif

/* ---- sections and keys -------------------------------------------------------------------- */

enum {
  SEC_MATERIAL,
  SEC_FOUNDATION,
  SEC_PUNCH,
  SEC_PROTOCOL,
  SEC_ADHESION,
  SEC_OUTPUT,
  SEC_SOLVER,
  SEC_UNITS, /* issue 21 */
  SEC_COUNT
};

typedef struct {
  const char *name;
  int required;
} sr_section_info;
extern const sr_section_info sr_section_desc[SEC_COUNT];

enum {
  K_MODEL,
  K_RHO,
  K_TAU,
  K_G,
  K_FTYPE,
  K_K_INF,
  K_E_INF,
  K_NU,
  K_B,
  K_L,
  K_SPACING,
  K_LATTICE,
  K_LAMBDA_S,
  K_C0BAR,
  K_BACKING,
  K_H,
  K_RADIUS,
  K_SHAPE,
  K_R,
  K_RADIUS_P,
  K_HALF_ANGLE,
  K_N_POWER,
  K_X0,
  K_Y0,
  K_PTYPE,
  K_CONTROL,
  K_DELTA_MAX,
  K_Q_MAX,
  K_T_HOLD,
  K_V,
  K_POINTS,
  K_LAW,
  K_DL_MAX,
  K_P_C,
  K_GC,
  K_B_ADH,
  K_CHI,
  K_P_C_FORCE,
  K_N,
  K_T_STOP,
  K_RTOL,
  K_PATCH,
  K_NX,
  K_NY,
  K_TILT_X,
  K_TILT_Y,
  K_SITES,
  K_STRENGTH,
  K_STRENGTH_M,
  K_STRENGTH_CV,
  K_STRENGTH_SEED,
  K_MAT_FILE, /* issue 21: [material] file, E_inf, E_0; [units] */
  K_MAT_E_INF,
  K_MAT_E_0,
  K_U_LENGTH,
  K_U_FORCE,
  K_U_TIME,
  K_U_STRESS,
  K_CYCLES, /* issue 22: [protocol] type = cyclic */
  K_DELTA_MIN,
  K_T_REST,
  K_T_APPROACH,
  K_FREQUENCY,
  K_SHARES,
  K_COUNT
};

/* list: the key may continue on indented lines (its value is a comma-separated list). */
typedef struct {
  int section;
  const char *name;
  int list;
} sr_key_info;
extern const sr_key_info sr_key_desc[K_COUNT];

/* ---- loader state ------------------------------------------------------------------------- */

/* One physical line's share of a value: the key line itself or one continuation line. */
typedef struct {
  char *text;
  int line;
} segment;

/* Raw text of one key as collected by the handler; line == 0 means the key is absent. */
typedef struct {
  int line;
  size_t nseg, cap;
  segment *seg;
} raw_value;

typedef enum { LINE_BLANK, LINE_COMMENT, LINE_CONT, LINE_SECTION, LINE_KEY } line_kind;

typedef struct {
  FILE *f; /* the source: a file, or (f NULL) the bytes mem[0..mem_len) */
  const unsigned char *mem;
  size_t mem_len, mem_pos;
  const char *path; /* the name in messages */
  char *err;
  size_t errlen;
  int status;                  /* first failure; SETAE_OK until then */
  int lineno;                  /* physical line last handed to inih */
  int nlines;                  /* lines in the source, once parsed */
  line_kind kind;              /* how inih will treat that line */
  int section;                 /* current section id, -1 before the first header */
  int key_open;                /* a key line was seen since the last header (inih's prev_name) */
  int last_key;                /* id of the key the continuation lines belong to, -1 if none */
  int section_line[SEC_COUNT]; /* line of each section header, 0 if absent */
  raw_value raw[K_COUNT];
} load_state;

/* Growable array of doubles. */
typedef struct {
  double *v;
  size_t n, cap;
} dvec;

/* issue 21: the units of a scene or material file ([units]), each as its SI factor (m, N, s,
 * Pa); a factor 0 is a unit not given. named 0: no [units] section. */
typedef struct {
  int named;
  double length, force, time, stress;
  char length_name[16], force_name[16], time_name[16], stress_name[40];
} sr_units;

/* Everything the file says, validated, before any setae object is built. */
typedef struct {
  int prony;
  double rho, tau;
  dvec g, taus;
  double k_inf;
  int fibrillar;          /* type = fibrillar or discrete (E_inf and the pillar geometry) */
  int discrete;           /* type = discrete */
  setae_discrete_array disc; /* discrete: backing, H (NaN unless a layer), radius (NaN: auto) */
  setae_punch punch;      /* [punch], unused fields NaN */
  int from_c0bar;         /* fibrillar given by E_inf and c0bar instead of the geometry */
  setae_fibril_array fib; /* E_inf and the pillar geometry (lambda_s NaN: 2b) */
  double c0bar;
  int table;
  int force;               /* control = force: v_max is Q_max, the points hold t:Q */
  double v_max, t_hold, V; /* delta_max or Q_max */
  dvec pt, pd;
  int *pline; /* the line of each point, pt.n of pline_cap */
  size_t pline_cap;
  setae_adhesion_law law;
  double dl_max;
  int gc_form; /* law = schapery given by Gc, b and chi instead of p_c */
  int force_form;  /* discrete: law pc or schapery given by the pillar force P_c */
  int kendall;     /* discrete: law schapery given by Gc alone (Kendall's P_c) */
  double p_c, Gc, b_adh, chi, P_c;
  size_t n;
  double t_stop;
  int has_rtol;
  double rtol;
  double tilt_x, tilt_y;  /* [punch] tilt (0: aligned) */
  long rect_nx, rect_ny; /* discrete: [foundation] patch = rectangle (0: disc) */
  /* discrete: [foundation] sites = FILE.csv (issue 20; scene_sites.c): the sites, their file
   * lines, optional c0 and strength (NULL when absent) and the strength column's kind (0 none,
   * 1 P_c [force], 2 dl_max [length], 3 p_c [pressure]) */
  size_t sites_n;
  double *sites_x, *sites_y, *sites_c0, *sites_str;
  int *sites_line;
  int sites_str_kind;
  setae_strength_law strength; /* [adhesion] strength (UNIFORM when absent) */
  double strength_shape;        /* its m or cv (NaN: uniform) */
  unsigned long strength_seed;  /* [adhesion] seed (0 when absent) */
  sr_units units;        /* issue 21: [units] (named 0: consistent, unnamed) */
  double mat_E_inf;      /* [material] E_inf or E_0 (as E_inf) in the scene's units; 0: not given */
  int mat_E_line;        /* the line that gave it (the scene's file = line for a material file) */
  char mat_E_where[512]; /* "FILE:LINE" of the key that gave it, for messages */
  /* issue 22: type = cyclic (scene_protocol.c): cycles, delta_min (NaN: to detachment), the
   * durations of the approach, retraction (NaN: to detachment) and rest; V, t_hold above */
  int cyclic;
  size_t cycles;
  double delta_min, t_approach, t_retract, t_rest;
} scene_values;

/* ---- shared helpers (scene_read.c) -------------------------------------------------------- */

/* the one number grammar: setae_parse_number (number.c) */
typedef setae_number_status num_status;
#define NUM_OK SETAE_NUMBER_OK
#define NUM_MALFORMED SETAE_NUMBER_MALFORMED
#define NUM_NONFINITE SETAE_NUMBER_NONFINITE
static inline num_status sr_parse_number(const char *s, double *out) {
  return setae_parse_number(s, out);
}

/* The ranges of numbers; the scale range is that of scene.h (SETAE_SCALE_MIN, SETAE_SCALE_MAX). */
typedef enum {
  RANGE_ANY,
  RANGE_SCALE,  /* a dimensional value > 0: in [SETAE_SCALE_MIN, SETAE_SCALE_MAX] */
  RANGE_SCALE0, /* a dimensional value >= 0: 0 or in the scale range */
  RANGE_WEIGHT, /* a Prony weight g: in [0, SETAE_SCALE_MAX] */
  RANGE_RHO,    /* the standard solid's rho: in [SETAE_SCALE_MIN, 1) */
  RANGE_POISSON,
  RANGE_RTOL,
  RANGE_OFFSET,     /* a signed coordinate: 0, or of magnitude in the scale range */
  RANGE_HALF_ANGLE, /* a cone's half angle: strictly inside (0, pi/2) [rad] */
  RANGE_POSITIVE    /* a dimensionless exponent > 0 */
} range;

#define SR_STR(x) #x
#define SR_XSTR(x) SR_STR(x) /* "1e-60" from SETAE_SCALE_MIN */
#define SR_MIN SR_XSTR(SETAE_SCALE_MIN)
#define SR_MAX SR_XSTR(SETAE_SCALE_MAX)

/* 1 if v (> 0) lies in the scale range [SETAE_SCALE_MIN, SETAE_SCALE_MAX]; 0 for NaN. */
static inline int sr_in_scale(double v) { return v >= SETAE_SCALE_MIN && v <= SETAE_SCALE_MAX; }
/* 1 if v is 0 or its magnitude lies in the scale range. */
static inline int sr_in_scale0(double v) { return v == 0 || sr_in_scale(v < 0 ? -v : v); }

/* Iterator over the comma-separated items of a list value, across its continuation lines. */
typedef struct {
  const raw_value *rv;
  size_t seg;
  const char *p; /* NULL: at the start of segment seg */
} list_iter;

/* Records the first failure: status and the message "FILE:LINE: ..." (line < 0: "FILE: ...").
 * Later failures are ignored so the message always describes the first problem found. */
void sr_fail(load_state *st, int status, int line, const char *fmt, ...) SETAE_PRINTF(4, 5);
/* Copies src into dst (n bytes, always terminated if n > 0) with every control byte (below 0x20,
 * and 0x7F) written as \xNN, so that echoed input never breaks a message's single line. Returns
 * the number of characters written. The one escape of every message that echoes input. */
size_t sr_escape(char *dst, size_t n, const char *src);
/* Copies [b, e) trimmed of whitespace into buf (truncated to buflen - 1 characters). */
void sr_copy_trimmed(char *buf, size_t buflen, const char *b, const char *e);
/* Parses text (of key k, on line) as a finite number in r. Returns 1, or 0 after recording
 * SETAE_ERR_PARSE (not a finite number) or SETAE_ERR_INVALID (out of range). */
int sr_number_in(load_state *st, int k, const char *text, int line, range r, double *out);
/* The single-line text of key k (present); NULL and a failure if it continues on further lines. */
const char *sr_scalar_text(load_state *st, int k);
/* Key k as a number in r; the key must be present. */
int sr_scalar_number(load_state *st, int k, range r, double *out);
/* Fails with "missing required key" (at the section header) if key k is absent; `when` names
 * the variant that needs it ("" if always required). Returns 1 if present. */
int sr_require(load_state *st, int k, const char *when);
/* Fails with "key not used by DISC = VALUE" if key k is present. Returns 1 if absent. */
int sr_forbid(load_state *st, int k, int disc);
/* The key of keys[0..n-1] that is present on the earliest line, or -1 if none is present. */
int sr_first_present(const load_state *st, const int keys[], size_t n);
/* sr_forbid() for the earliest present key of keys[0..n-1]. Returns 1 if none is present. */
int sr_forbid_any(load_state *st, const int keys[], size_t n, int disc);
/* Matches the (present) key k against names[0..count-1]; returns the index, or -1 after a
 * SETAE_ERR_PARSE failure that lists `expected`. */
int sr_choice(load_state *st, int k, const char *const names[], int count, const char *expected);
/* Stores the next item (trimmed) in buf with its line and returns 1; returns 0 at the end.
 * A line may end with ',' (or be empty, as in "g =") when the list continues on the next line. */
int sr_list_next(list_iter *it, char *buf, size_t buflen, int *line);
/* Appends x to v; 0 and a failure on allocation failure. */
int sr_dvec_push(load_state *st, dvec *v, double x);
/* List key k (present) as numbers in r, appended to out. */
int sr_number_list(load_state *st, int k, range r, dvec *out);
/* Fails with "missing required section" if the header of section sec was not seen (and sec is
 * required). Returns 1 if the section is present. */
int sr_section_present(load_state *st, int sec);
/* [foundation] sites = FILE.csv into v (scene_sites.c); 1, or 0 after a failure at the key. */
int sr_read_sites(load_state *st, scene_values *v);
/* Frees the sites of v. */
void sr_sites_free(scene_values *v);

/* ---- the section readers: validate one section into v; 1 on success ----------------------- */

int sr_read_material(load_state *st, scene_values *v);   /* scene_material.c */
int sr_read_foundation(load_state *st, scene_values *v); /* scene_foundation.c */
int sr_read_punch(load_state *st, scene_values *v);      /* scene_punch.c */
int sr_read_protocol(load_state *st, scene_values *v);   /* scene_protocol.c */
int sr_read_adhesion(load_state *st, scene_values *v);   /* scene_adhesion.c */
int sr_read_output(load_state *st, scene_values *v);     /* scene_output.c */
int sr_read_solver(load_state *st, scene_values *v);     /* scene_output.c */
/* issue 21 (scene_units.c): [units] of a scene (scene = 1: length, force and time required) or
 * of a material file (time, and stress or length and force, each where needed); a stress given
 * must equal force/length^2. */
int sr_read_units(load_state *st, int scene, sr_units *u);
/* issue 21 (scene_read.c): [material] file = PATH, the material of the file (resolved relative
 * to the directory of st->path) into v, converted to the scene's units (v->units, read first). */
int sr_read_material_file(load_state *st, scene_values *v);
/* issue 21 (scene_units.c): the material's E_inf (v->mat_E_inf) into the foundation's [foundation]
 * E_inf when the foundation is fibrillar or discrete: the key is filled in when absent, and
 * must be the same number (to 1e-12 relative) when present. */
int sr_material_modulus(load_state *st, scene_values *v);
/* issue 21 (scene_units.c): the SI factor of a time unit's name (s, ms, us, min, h); 0 if none. */
double sr_time_si(const char *name);

/* Reports a setter's failure status rc at the line of key k. Returns 0 if rc failed. */
int sr_setter_ok(load_state *st, int rc, int k, const char *what);
/* Reports the status rc of a material create at the key that holds the spectrum: g (prony) or
 * rho (standard-solid), naming the interconversion when it failed. Returns 0 if rc failed. */
int sr_material_ok(load_state *st, const scene_values *v, int rc);
/* Builds the scene from validated values through the public setters and checks it. On failure
 * records the status and frees everything; on success *out owns the scene (scene_build.c). */
void sr_build(load_state *st, const scene_values *v, setae_scene **out);

#endif
