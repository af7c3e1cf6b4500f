"""The shared library libsetae.so, loaded with cffi in ABI mode (no compiled extension).

The declarations below are copied from the public headers include/setae/*.h (only what the
package calls; enums are passed as int, opaque handles as pointers, the summary structs as
void *). Which library is loaded, in this order:

  1. the file named by the environment variable SETAE_LIBRARY (a path), if set;
  2. the library recorded at install time in setae/_config.py (cmake --install writes it, as a
     path relative to the package, so the installed prefix may be moved);
  3. libsetae.so.<ABI_MAJOR> by the dynamic linker's search (LD_LIBRARY_PATH, ld.so.cache).

The library must have the soname major version this package was written for (ABI_MAJOR):
another one, a file that is not libsetae, or no library at all is one ImportError that says
what was looked for and what was found.
"""

import os

import cffi

# The soname major version of libsetae whose ABI the declarations below describe.
ABI_MAJOR = 0

CDEF = r"""
typedef struct setae_scene setae_scene;
typedef struct setae_solver setae_solver;
typedef struct setae_discrete setae_discrete;
typedef struct setae_formulas setae_formulas;
typedef struct setae_sweep setae_sweep;

const char *setae_version(void);
int setae_version_number(void);
const char *setae_strerror(int status);
const char *setae_sweep_status_name(int status);

int setae_scene_load(const char *path, setae_scene **out, char *err, size_t errlen);
int setae_scene_load_mem(const char *name, const void *data, size_t len, setae_scene **out,
                         char *err, size_t errlen);
void setae_scene_free(setae_scene **s);
setae_scene *setae_scene_clone(const setae_scene *s);
int setae_scene_set_param(setae_scene *s, const char *key, double value, char *err,
                          size_t errlen);
int setae_scene_get_param(const setae_scene *s, const char *key, double *value, char *err,
                          size_t errlen);
int setae_scene_check(const setae_scene *s, char *msg, size_t msglen);
int setae_scene_foundation(const setae_scene *s);
int setae_scene_set_rtol(setae_scene *s, double rtol);

typedef struct { double t, delta, a, Q; int phase; int is_event; } setae_row;
typedef struct { double t, r, p; } setae_pressure_row;
const char *setae_phase_name(int ph);

int setae_solver_create(const setae_scene *scene, setae_solver **out);
void setae_solver_free(setae_solver **s);
int setae_solver_set_output_times(setae_solver *s, size_t n, const double t[]);
int setae_solver_set_pressure_times(setae_solver *s, size_t n, const double t[], size_t nr);
size_t setae_solver_npressure(const setae_solver *s);
const setae_pressure_row *setae_solver_pressure(const setae_solver *s);
int setae_solver_set_summary_only(setae_solver *s, int on);
int setae_solver_run(setae_solver *s);
const char *setae_solver_message(const setae_solver *s);
const void *setae_solver_summary(const setae_solver *s);
size_t setae_solver_nrows(const setae_solver *s);
const setae_row *setae_solver_rows(const setae_solver *s);
int setae_summary_check_finite(const void *S, char *err, size_t errlen);
int setae_output_check_finite(const setae_solver *s, char *err, size_t errlen);
int setae_summary_json(const setae_scene *scene, const setae_solver *s, char **out);

typedef struct { double t, delta, a, Q; size_t n_attached; int is_event; } setae_discrete_row;
typedef struct { double t, x, y, P, delta; int state; double strength; } setae_pillar_row;
const char *setae_pillar_state_name(int s);
int setae_discrete_create(const setae_scene *scene, setae_discrete **out, char *msg,
                          size_t msglen);
void setae_discrete_free(setae_discrete **d);
int setae_discrete_set_output_times(setae_discrete *d, size_t n, const double t[]);
int setae_discrete_set_event_rows(setae_discrete *d, int on);
int setae_discrete_set_pillar_times(setae_discrete *d, size_t n, const double t[]);
int setae_discrete_run(setae_discrete *d);
const char *setae_discrete_message(const setae_discrete *d);
const void *setae_discrete_get_summary(const setae_discrete *d);
size_t setae_discrete_nrows(const setae_discrete *d);
const setae_discrete_row *setae_discrete_rows(const setae_discrete *d);
const char *setae_discrete_row_phase(const setae_discrete *d, size_t k);
size_t setae_discrete_npillar_rows(const setae_discrete *d);
const setae_pillar_row *setae_discrete_pillar_rows(const setae_discrete *d);
int setae_discrete_summary_check_finite(const void *S, const setae_scene *scene, char *err,
                                        size_t errlen);
int setae_discrete_check_finite(const setae_discrete *d, const setae_scene *scene, char *err,
                                size_t errlen);
int setae_discrete_summary_json(const setae_scene *scene, const setae_discrete *d, char **out);

typedef struct {
  int id;
  double value, converged, check, rel_diff, convergence, predicted;
  int verdict;
  const char *reason;
} setae_formula_row;
const char *setae_verdict_name(int v);
const char *setae_formulas_label(int id);
const char *setae_formulas_quantity(int id);
const char *setae_formulas_unit(int id);
int setae_formulas_create(const setae_scene *scene, setae_formulas **out);
void setae_formulas_free(setae_formulas **f);
int setae_formulas_set_rtol(setae_formulas *f, double rtol, double rtol_check);
int setae_formulas_run(setae_formulas *f);
const char *setae_formulas_message(const setae_formulas *f);
const char *setae_formulas_why_none(const setae_formulas *f);
size_t setae_formulas_nrows(const setae_formulas *f);
const setae_formula_row *setae_formulas_rows(const setae_formulas *f);

typedef struct setae_json setae_json;
typedef struct {
  void (*number)(void *ctx, const char *key, double v);
  void (*integer)(void *ctx, const char *key, long v);
  void (*text)(void *ctx, const char *key, const char *v);
  void *ctx;
} setae_summary_visitor;
int setae_json_create(setae_json **out);
setae_summary_visitor setae_json_visitor(setae_json *j);
int setae_json_print(const setae_json *j, char **out);
void setae_json_free(setae_json **j);
void setae_summary_visit(const setae_scene *scene, const setae_solver *s,
                         const setae_summary_visitor *v);
void setae_discrete_summary_visit(const setae_scene *scene, const setae_discrete *d,
                                  const setae_summary_visitor *v);

/* setae/fit.h (SETAE_SCENE_FIT_MAX = 7, SETAE_FIT_SETS_MAX = 16) */
typedef struct {
  int axis;
  size_t n;
  double *x, *Q, *sigma;
  char x_unit[32], Q_unit[32];
} setae_curve;
typedef struct {
  const setae_scene *scene;
  const setae_curve *curve;
} setae_fit_set;
typedef struct {
  size_t max_iter;
  double rtol;
  double h_rel;
  double xtol;
  double gtol;
  double ftol;
  double sv_tol;
  int weights;
  double rel_floor;
  double edge_factor;
  int force;
  unsigned threads;
} setae_scene_fit_options;
typedef struct {
  size_t p;
  double estimate[7];
  double se[7];
  double corr[49];
  int singular[7];
  int degenerate[7];
  double sv_ratio;
  size_t n;
  size_t nsets;
  double rms;
  double rms_scaled;
  double chi2_dof;
  double rms_set[16];
  double rms_set_scaled[16];
  double scale;
  int weights;
  size_t runs;
  size_t failed_runs;
  size_t iterations;
  int converged;
  char message[320];
  double est_run_seconds, est_fit_seconds;
  int random_strengths;
  double seed;
  int misfit;
  int resid_tested;
  double runs_z, lag1_autocorr, lag1_z;
  size_t sign_flipped;
  double sign_cosine;
  char sign_message[320];
} setae_scene_fit_result;
const char *setae_fit_weights_name(int w);
int setae_fit_scenes(size_t nsets, const setae_fit_set sets[], size_t nvary,
                     const char *const keys[], const double start[],
                     const setae_scene_fit_options *opt, setae_scene_fit_result *result);

typedef struct {
  int kind;
  size_t n;
  double *x;
  double *E;
  double *E2;
  char *source;
  int *line;
  char x_name[16];
  double x_scale;
  double E_scale;
  char columns[128];
  char ignored[128];
  int shear;
  double nu;
} setae_fit_data;
typedef struct {
  size_t terms;
} setae_fit_options;
typedef struct {
  int kind;
  double E_inf;
  double E_0;
  size_t n;
  double *E;
  double *tau;
  double *g;
  double rms;
  double rms_nnls;
  size_t worst;
  int worst_loss;
  double worst_value;
  size_t iterations;
  int refined;
  double tau_lo, tau_hi;
  double E_inf_se, rho_se;
  double E_relaxed_data, E_glassy_data;
  int E_inf_extrapolated, E_0_extrapolated;
  int misfit;
  int resid_tested;
  double runs_z, lag1_autocorr, lag1_z;
} setae_fit_result;
int setae_fit_data_load(const char *path, const char *units, setae_fit_data *out, char *err,
                        size_t errlen);
int setae_fit_data_load_nu(const char *path, const char *units, double nu, setae_fit_data *out,
                           char *err, size_t errlen);
void setae_fit_data_clear(setae_fit_data *d);
int setae_fit_prony(const setae_fit_data *d, const setae_fit_options *opt, setae_fit_result *r,
                    char *err, size_t errlen);
void setae_fit_result_clear(setae_fit_result *r);

void free(void *p);
"""

ffi = cffi.FFI()
ffi.cdef(CDEF)

# Symbols whose absence means the file is not a libsetae this package can use.
_REQUIRED = ("setae_version", "setae_scene_load_mem", "setae_scene_clone", "setae_summary_json",
             "setae_discrete_summary_json", "setae_scene_set_param")


def _candidates():
    """(description, path or soname) in the order of the module docstring."""
    env = os.environ.get("SETAE_LIBRARY")
    if env:
        return [("SETAE_LIBRARY=" + env, env)]
    out = []
    try:
        from . import _config  # written by cmake --install
        path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                             _config.LIBRARY))
        out.append(("the installed library " + path + " (setae/_config.py)", path))
    except ImportError:
        pass
    soname = "libsetae.so.%d" % ABI_MAJOR
    out.append((soname + " on the dynamic linker's search path", soname))
    return out


def _load():
    tried = []
    for what, name in _candidates():
        try:
            lib = ffi.dlopen(name)
        except OSError as e:
            tried.append("%s: %s" % (what, str(e).strip()))
            continue
        missing = [s for s in _REQUIRED if not hasattr(lib, s)]
        if missing:
            raise ImportError("setae: %s is not a libsetae of ABI %d: it has no %s"
                              % (what, ABI_MAJOR, ", ".join(missing)))
        version = ffi.string(lib.setae_version()).decode()
        major = lib.setae_version_number() // 10000
        if major != ABI_MAJOR:
            raise ImportError("setae: found libsetae %s (soname major %d) at %s; this package "
                              "needs libsetae.so.%d (set SETAE_LIBRARY to its path)"
                              % (version, major, what, ABI_MAJOR))
        return lib, name, version
    raise ImportError("setae: libsetae.so.%d not found; looked for %s (set SETAE_LIBRARY to "
                      "the library's path)" % (ABI_MAJOR, "; ".join(tried)))


lib, LIBRARY, LIBRARY_VERSION = _load()
libc = ffi.dlopen(None)
