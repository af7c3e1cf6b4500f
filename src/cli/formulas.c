/* formulas.c: 'setae formulas SCENE [--format text|json]', the paper's closed forms next to the
 * converged answer with a verdict (setae/formulas.h); argument parsing and printing only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/io.h"
#include "setae/scene.h"

static const char *usage_formulas =
    "usage: setae formulas SCENE [--format text|json] [--rtol X] [--rtol-check X]\n"
    "\n"
    "For a step-hold-retract scene under displacement control with law schapery (Section 5,\n"
    "eqs. 61-90) or law slp (Section 2, exact), prints each formula of the paper: its value,\n"
    "the converged solver's value, their difference, the small parameters that control it and\n"
    "a verdict: 'holds' (predicted error <= 1 %), 'rough' (<= 10 %) or 'does not apply', with\n"
    "the reason. The criterion is stated in include/setae/formulas.h and validation/README.md.\n"
    "The verdict is never better than the measured difference from the converged answer (the\n"
    "same classes), and is 'unverified' when the convergence check failed or moved the\n"
    "converged answer by more than a tenth of max(rel_diff, 1 %).\n"
    "A scene with no formula (law none or pc, force control, a table, a discrete array) gets\n"
    "one line saying why, and exit status 0.\n"
    "\n"
    "  --format F      text (default: key = value lines, one block per formula) or json: one\n"
    "                  JSON object on one line, the text's keys in its order (the parameters\n"
    "                  as \"params\", the blocks as \"formulas\"), numbers that read back as\n"
    "                  the same double, nan as null\n"
    "  --rtol X        the converged run's tolerance (default 1e-10)\n"
    "  --rtol-check X  the convergence check's tolerance (default 1e-12; 0: no check)\n"
    "\n"
    "Exit status 2 for bad input, 3 if the solver failed.\n";

/* one number in [1e-14, 1e-2] (or 0 when zero_ok); 0 on success, else one line and 1 */
static int parse_tol(const char *opt, const char *arg, int zero_ok, double *out) {
  char msg[1200];
  if (!cli_parse_tol(opt, arg, zero_ok, out, msg, sizeof msg)) return 0;
  fprintf(stderr, "setae formulas: %s\n", msg);
  return 1;
}

static const char *law_name(int law) { return law == SETAE_ADHESION_SLP ? "slp" : "schapery"; }

typedef struct {
  const char *key;
  double v;
} kv;

/* the parameters, in printing order */
static size_t param_list(const setae_formulas_params *p, kv out[]) {
  size_t n = 0;
  const kv all[] = {{"rho", p->rho},
                    {"tau_R", p->tau_R},
                    {"eta", p->eta},
                    {"k_inf", p->k_inf},
                    {"R", p->R},
                    {"delta00", p->delta00},
                    {"t_m", p->t_m},
                    {"V", p->V},
                    {"p_c", p->p_c},
                    {"pbar_c", p->pbar_c},
                    {"pbar_c_over_delta00", p->P},
                    {"threshold_sqrt_rho", p->threshold},
                    {"dl_max", p->dl_max},
                    {"a_m", p->a_m},
                    {"Q_s", p->Q_s},
                    {"eps1", p->eps1},
                    {"D0", p->D0},
                    {"T_debond", p->T},
                    {"etaD0", p->etaD0},
                    {"mu_inc", p->mu_inc},
                    {"mu_end", p->mu_end},
                    {"dwell", p->dwell}};
  for (size_t k = 0; k < sizeof all / sizeof all[0]; k++) out[n++] = all[k];
  return n;
}

/* the small parameters of row id: their keys and values (n returned) */
static size_t small_list(setae_formula_id id, const setae_formulas_params *p, kv out[]) {
  const unsigned c = setae_formulas_controls(id);
  const kv all[] = {{"eps1", p->eps1},     {"etaD0", p->etaD0},   {"mu_inc", p->mu_inc},
                    {"mu_end", p->mu_end}, {"dwell", p->dwell},   {"pbar_c_over_delta00", p->P}};
  size_t n = 0;
  for (unsigned k = 0; k < 6; k++)
    if (c & (1u << k)) out[n++] = all[k];
  return n;
}

static int print_json(const char *scene, const setae_formulas *f) {
  char b[1024];
  cJSON *root = cJSON_CreateObject();
  int ok = root != NULL;
  ok = ok && cJSON_AddStringToObject(root, "scene", ESC(b, scene));
  const char *why = setae_formulas_why_none(f);
  if (why) {
    ok = ok && cJSON_AddStringToObject(root, "none", why);
    ok = ok && cJSON_AddArrayToObject(root, "formulas");
  } else {
    const setae_formulas_params *p = setae_formulas_get_params(f);
    ok = ok && cJSON_AddStringToObject(root, "law", law_name(p->law));
    ok = ok && cJSON_AddItemToObject(root, "rtol", cli_json_number(setae_formulas_rtol(f)));
    ok = ok && cJSON_AddItemToObject(root, "rtol_check",
                                     cli_json_number(setae_formulas_rtol_check(f)));
    cJSON *par = ok ? cJSON_AddObjectToObject(root, "params") : NULL;
    ok = par != NULL;
    kv l[32];
    size_t np = param_list(p, l);
    for (size_t k = 0; ok && k < np; k++)
      ok = cJSON_AddItemToObject(par, l[k].key, cli_json_number(l[k].v)); /* NaN: null */
    cJSON *arr = ok ? cJSON_AddArrayToObject(root, "formulas") : NULL;
    ok = arr != NULL;
    const setae_formula_row *r = setae_formulas_rows(f);
    for (size_t k = 0; ok && k < setae_formulas_nrows(f); k++) {
      cJSON *o = cJSON_CreateObject();
      ok = o && cJSON_AddItemToArray(arr, o);
      /* the keys of the text's block, in its order */
      ok = ok && cJSON_AddStringToObject(o, "formula", setae_formulas_label(r[k].id));
      ok = ok && cJSON_AddStringToObject(o, "quantity", setae_formulas_quantity(r[k].id));
      ok = ok && cJSON_AddStringToObject(o, "unit", setae_formulas_unit(r[k].id));
      const char *nk[] = {"value", "converged", "check", "rel_diff", "convergence",
                          "predicted_error"};
      const double nv[] = {r[k].value,    r[k].converged,   r[k].check,
                           r[k].rel_diff, r[k].convergence, r[k].predicted};
      for (size_t j = 0; ok && j < 6; j++) ok = cJSON_AddItemToObject(o, nk[j], cli_json_number(nv[j]));
      ok = ok && cJSON_AddStringToObject(o, "verdict", setae_verdict_name(r[k].verdict));
      ok = ok && cJSON_AddStringToObject(o, "reason", r[k].reason);
      cJSON *sp = ok ? cJSON_AddObjectToObject(o, "small_parameters") : NULL;
      ok = sp != NULL;
      kv sl[6];
      size_t ns = small_list(r[k].id, p, sl);
      for (size_t j = 0; ok && j < ns; j++) ok = cJSON_AddItemToObject(sp, sl[j].key, cli_json_number(sl[j].v));
    }
  }
  char *txt = ok ? cJSON_PrintUnformatted(root) : NULL;
  cJSON_Delete(root);
  if (!txt) {
    fprintf(stderr, "setae formulas: out of memory\n");
    return EXIT_SOLVER;
  }
  puts(txt);
  cJSON_free(txt);
  return 0;
}

static void print_text(const char *scene, const setae_formulas *f) {
  char b[1024];
  const char *why = setae_formulas_why_none(f);
  if (why) {
    printf("no formula applies to %s: %s\n", ESC(b, scene), why);
    return;
  }
  const setae_formulas_params *p = setae_formulas_get_params(f);
  printf("scene = %s\nlaw = %s\nrtol = %g\nrtol_check = %g\n", ESC(b, scene), law_name(p->law),
         setae_formulas_rtol(f), setae_formulas_rtol_check(f));
  kv l[32];
  size_t np = param_list(p, l);
  for (size_t k = 0; k < np; k++) printf("%s = %.10g\n", l[k].key, l[k].v);
  const setae_formula_row *r = setae_formulas_rows(f);
  for (size_t k = 0; k < setae_formulas_nrows(f); k++) {
    printf("\nformula = %s\nquantity = %s\nunit = %s\nvalue = %.10g\nconverged = %.10g\n"
           "check = %.10g\nrel_diff = %.3e\nconvergence = %.3e\npredicted_error = %.3e\n"
           "verdict = %s\nreason = %s\n",
           setae_formulas_label(r[k].id), setae_formulas_quantity(r[k].id),
           setae_formulas_unit(r[k].id), r[k].value, r[k].converged, r[k].check, r[k].rel_diff,
           r[k].convergence, r[k].predicted, setae_verdict_name(r[k].verdict), r[k].reason);
    kv sl[6];
    size_t ns = small_list(r[k].id, p, sl);
    printf("small_parameters =");
    for (size_t j = 0; j < ns; j++) printf("%s %s %.4g", j ? "," : "", sl[j].key, sl[j].v);
    printf("%s\n", ns ? "" : " none (exact)");
  }
}

int cli_formulas(int argc, char **argv) {
  char b[1024], err[1024];
  const char *file = NULL;
  int json = 0;
  double rtol = 1e-10, rtol_check = 1e-12;
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = NULL;
    if (cli_is_help(o)) {
      fputs(usage_formulas, stdout);
      return 0;
    }
    if (cli_opt(argc, argv, &i, "--format", NULL, &val)) {
      if ((json = cli_parse_format("setae formulas", val)) < 0) return EXIT_INPUT;
    } else if (cli_opt(argc, argv, &i, "--rtol-check", NULL, &val)) {
      if (parse_tol("--rtol-check", val, 1, &rtol_check)) return EXIT_INPUT;
    } else if (cli_opt(argc, argv, &i, "--rtol", NULL, &val)) {
      if (parse_tol("--rtol", val, 0, &rtol)) return EXIT_INPUT;
    } else if (o[0] == '-' && o[1]) {
      fprintf(stderr, "setae formulas: unknown option '%s' (see 'setae formulas --help')\n",
              ESC(b, o));
      return EXIT_INPUT;
    } else if (!file) {
      file = o;
    } else {
      fprintf(stderr, "setae formulas: unexpected argument '%s'\n", ESC(b, o));
      return EXIT_INPUT;
    }
  }
  if (!file) {
    fprintf(stderr, "setae formulas: expected a SCENE file (see 'setae formulas --help')\n");
    return EXIT_INPUT;
  }
  setae_scene *sc = NULL;
  if (setae_scene_load(file, &sc, err, sizeof err) != SETAE_OK) {
    cli_report("setae formulas", err);
    return EXIT_INPUT;
  }
  setae_formulas *f = NULL;
  int st = setae_formulas_create(sc, &f);
  setae_scene_free(&sc);
  if (st != SETAE_OK) {
    fprintf(stderr, "setae formulas: %s: %s\n", ESC(b, file), setae_strerror(st));
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  st = setae_formulas_set_rtol(f, rtol, rtol_check);
  st = st ? st : setae_formulas_run(f);
  if (st != SETAE_OK) {
    fprintf(stderr, "setae formulas: %s: %s\n", ESC(b, file),
            *setae_formulas_message(f) ? setae_formulas_message(f) : setae_strerror(st));
    setae_formulas_free(&f);
    return cli_run_exit_code(st);
  }
  /* results checked finite before printing: every formula value, and every converged value
   * (NaN, printed 'nan', where the solver could not give it: a(t_h) or gamma, see the header) */
  const setae_formula_row *r = setae_formulas_rows(f);
  for (size_t k = 0; k < setae_formulas_nrows(f); k++) {
    if (!isfinite(r[k].value) || isinf(r[k].converged)) {
      fprintf(stderr, "setae formulas: %s: formula %s: a value is not finite (formula %g, "
                      "solver %g)\n",
              ESC(b, file), setae_formulas_label(r[k].id), r[k].value, r[k].converged);
      setae_formulas_free(&f);
      return EXIT_SOLVER;
    }
  }
  int code = 0;
  if (json) code = print_json(file, f);
  else print_text(file, f);
  setae_formulas_free(&f);
  return code;
}
