/* scene_build.c: the scene built from validated values through the public setters, with setter and
 * check failures reported at their keys. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_reader.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

/* ---- building the scene ------------------------------------------------------------------- */

/* Reports a setter's failure status rc at the line of key k. Returns 0 if rc failed. */
int sr_setter_ok(load_state *st, int rc, int k, const char *what) {
  if (rc == SETAE_OK) return 1;
  sr_fail(st, rc, st->raw[k].line, "[%s] %s: %s: %s", sr_section_desc[sr_key_desc[k].section].name,
          sr_key_desc[k].name, what, setae_strerror(rc));
  return 0;
}

/* Reports a failure of setae_scene_check at the key (and for a table the point) it blames. */
static void check_failed(load_state *st, const scene_values *v, int rc, setae_scene_fault fault,
                         size_t knot, const char *why) {
  int k = K_PTYPE;
  switch (fault) {
  case SETAE_SCENE_FAULT_LAW:
    sr_fail(st, rc, st->raw[K_LAW].line,
            "[adhesion] law: expected law = none with a force table that unloads (%s), got '%s'",
            why, st->raw[K_LAW].seg[0].text);
    return;
  case SETAE_SCENE_FAULT_KNOT:
    if (v->table && knot < v->pt.n) {
      sr_fail(st, rc, v->pline[knot], "[protocol] points: %s; got point %zu, %.15g:%.15g", why,
              knot + 1, v->pt.v[knot], v->pd.v[knot]);
      return;
    }
    k = K_PTYPE;
    break;
  case SETAE_SCENE_FAULT_MATERIAL: k = K_MODEL; break;
  case SETAE_SCENE_FAULT_FOUNDATION: k = K_FTYPE; break;
  case SETAE_SCENE_FAULT_PUNCH: k = K_SHAPE; break;
  case SETAE_SCENE_FAULT_PUNCH_SHAPE:
    /* the shape, or the first offset that is not 0 */
    k = v->punch.shape != SETAE_PUNCH_SPHERE ? K_SHAPE
        : v->punch.x0 != 0                  ? K_X0
        : v->punch.y0 != 0                  ? K_Y0
        : v->tilt_x != 0                    ? K_TILT_X
                                            : K_TILT_Y;
    break;
  case SETAE_SCENE_FAULT_LAW_CONSTANT:
    k = v->force_form ? K_P_C_FORCE : v->kendall || v->gc_form ? K_GC : K_P_C;
    break;
  case SETAE_SCENE_FAULT_T_STOP:
    if (!st->raw[K_T_STOP].line) {
      sr_fail(st, rc, st->section_line[SEC_OUTPUT], "[output] t_stop: %s", why);
      return;
    }
    k = K_T_STOP;
    break;
  case SETAE_SCENE_FAULT_STRENGTH: k = K_STRENGTH; break;
  case SETAE_SCENE_FAULT_PROTOCOL:
  case SETAE_SCENE_FAULT_NONE: k = K_PTYPE; break;
  }
  sr_fail(st, rc, st->raw[k].line, "[%s] %s: %s", sr_section_desc[sr_key_desc[k].section].name,
          sr_key_desc[k].name, why);
}

/* Issue 20: the explicit sites into the scene; the strength column must be the law's (P_c or p_c
 * for pc and schapery, dl_max for slp with dl_max > 0, its scale), p_c becomes P_c = p_c A_e. */
static int sr_sites_set(load_state *st, const scene_values *v, setae_scene *scene) {
  static const char *const kinds[] = {"", "P_c", "dl_max", "p_c"};
  int line = st->raw[K_SITES].line, kind = v->sites_str_kind;
  int pc = v->law == SETAE_ADHESION_PC || v->law == SETAE_ADHESION_SCHAPERY;
  if ((kind == 1 || kind == 3) && !pc) {
    sr_fail(st, SETAE_ERR_INVALID, line,
            "[foundation] sites: column %s is the pillar strength of law = pc or schapery, not "
            "of the law given ([adhesion] law)",
            kinds[kind]);
    return 0;
  }
  if (kind == 2 && !(v->law == SETAE_ADHESION_SLP && v->dl_max > 0)) {
    sr_fail(st, SETAE_ERR_INVALID, line,
            "[foundation] sites: column dl_max is the pillar strength of law = slp, with "
            "[adhesion] dl_max > 0 as its scale");
    return 0;
  }
  double *str = v->sites_str;
  if (kind == 3) { /* P_c = p_c A_e */
    str = malloc(v->sites_n * sizeof *str);
    if (!str) {
      sr_fail(st, SETAE_ERR_NOMEM, line, "[foundation] sites: out of memory");
      return 0;
    }
    double s = v->fib.spacing;
    double A_e = v->fib.lattice == SETAE_LATTICE_SQUARE ? s * s : 0.5 * sqrt(3.0) * s * s;
    for (size_t k = 0; k < v->sites_n; k++) str[k] = v->sites_str[k] * A_e;
  }
  int rc = setae_scene_set_sites(scene, v->sites_n, v->sites_x, v->sites_y, v->sites_c0, str);
  if (str != v->sites_str) free(str);
  if (rc != SETAE_OK) {
    sr_fail(st, rc, line, "[foundation] sites: %s",
            rc == SETAE_ERR_INVALID ? "a pillar strength p_c A_e out of range"
                                    : setae_strerror(rc));
    return 0;
  }
  return 1;
}

/* Builds the scene from validated values through the public setters and checks it. On failure
 * records the status and frees everything; on success *out owns the scene. */
void sr_build(load_state *st, const scene_values *v, setae_scene **out) {
  setae_scene *scene = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int rc = setae_scene_create(&scene);
  if (rc != SETAE_OK) {
    sr_fail(st, rc, -1, "cannot create the scene: %s", setae_strerror(rc));
    return;
  }
  rc = v->prony ? setae_material_create_prony(v->g.n, v->g.v, v->taus.v, &m)
                : setae_material_create_standard_solid(v->rho, v->tau, &m);
  int ok = sr_material_ok(st, v, rc);
  ok = ok &&
       sr_setter_ok(st, setae_scene_set_material(scene, m), K_MODEL, "cannot set the material");
  if (ok && !v->fibrillar) {
    ok = sr_setter_ok(st, setae_scene_set_winkler(scene, v->k_inf), K_K_INF, "rejected");
  } else if (ok) {
    rc = v->discrete     ? setae_scene_set_discrete(scene, &v->disc)
         : v->from_c0bar ? setae_scene_set_fibrillar_c0bar(scene, v->fib.E_inf, v->c0bar)
                         : setae_scene_set_fibrillar(scene, &v->fib);
    if (rc == SETAE_OK && v->discrete && v->rect_nx > 0)
      rc = setae_scene_set_rectangle(scene, v->rect_nx, v->rect_ny);
    if (rc == SETAE_OK && v->discrete && v->sites_n > 0 && !sr_sites_set(st, v, scene)) {
      setae_scene_free(&scene);
      setae_material_free(&m);
      return;
    }
    if (rc == SETAE_ERR_INVALID) {
      /* each input is in range, but k_inf = E_inf / c0bar is not (1e60 / 1e-60, ...) */
      sr_fail(st, rc, st->raw[K_E_INF].line,
              "[foundation] E_inf: expected values that give a stiffness k_inf = E_inf/c0bar in "
              "[" SR_MIN ", " SR_MAX "], got E_inf = %s with %s",
              st->raw[K_E_INF].seg[0].text, v->from_c0bar ? "that c0bar" : "that pillar geometry");
      ok = 0;
    } else {
      ok = sr_setter_ok(st, rc, v->from_c0bar ? K_C0BAR : K_E_INF, "rejected");
    }
  }
  ok = ok && sr_setter_ok(st, setae_scene_set_punch(scene, &v->punch), K_SHAPE, "rejected");
  if (ok && (v->tilt_x != 0 || v->tilt_y != 0))
    ok = sr_setter_ok(st, setae_scene_set_punch_tilt(scene, v->tilt_x, v->tilt_y),
                      v->tilt_x != 0 ? K_TILT_X : K_TILT_Y, "rejected");
  if (ok) {
    setae_control control = v->force ? SETAE_CONTROL_FORCE : SETAE_CONTROL_DISPLACEMENT;
    rc = v->cyclic ? setae_protocol_create_cyclic(control, v->cycles, v->v_max, v->delta_min,
                                                  v->t_approach, v->t_hold, v->t_retract, v->V,
                                                  v->t_rest, &p)
         : v->table ? setae_protocol_create_table(control, v->pt.n, v->pt.v, v->pd.v, &p)
                    : setae_protocol_create_step_hold_retract(control, v->v_max, v->t_hold, v->V, &p);
    ok = sr_setter_ok(st, rc, v->table ? K_POINTS : K_PTYPE, "cannot create the protocol");
  }
  ok = ok &&
       sr_setter_ok(st, setae_scene_set_protocol(scene, p), K_PTYPE, "cannot set the protocol");
  if (ok) {
    switch (v->law) {
    case SETAE_ADHESION_NONE:
      ok = sr_setter_ok(st, setae_scene_set_adhesion_none(scene), K_LAW, "rejected");
      break;
    case SETAE_ADHESION_SLP:
      ok = sr_setter_ok(st, setae_scene_set_adhesion_slp(scene, v->dl_max), K_DL_MAX, "rejected");
      break;
    case SETAE_ADHESION_PC:
      ok = v->force_form ? sr_setter_ok(st, setae_scene_set_adhesion_pc_force(scene, v->P_c),
                                        K_P_C_FORCE, "rejected")
                         : sr_setter_ok(st, setae_scene_set_adhesion_pc(scene, v->p_c), K_P_C,
                                        "rejected");
      break;
    case SETAE_ADHESION_SCHAPERY:
      if (v->force_form) {
        ok = sr_setter_ok(st, setae_scene_set_adhesion_schapery_force(scene, v->P_c),
                          K_P_C_FORCE, "rejected");
        break;
      }
      if (v->kendall) {
        rc = setae_scene_set_adhesion_schapery_kendall(scene, v->Gc);
        if (rc == SETAE_ERR_INVALID) {
          /* Gc is in range, but P_c is not: 1e60 * 1e60 * 1e60^3, ... */
          sr_fail(st, rc, st->raw[K_GC].line,
                  "[adhesion] Gc: expected a value that gives a critical pillar force "
                  "P_c = sqrt(8 pi E_inf Gc b^3) in [" SR_MIN ", " SR_MAX
                  "] (b and E_inf of [foundation]), got Gc = %s",
                  st->raw[K_GC].seg[0].text);
          ok = 0;
        } else {
          ok = sr_setter_ok(st, rc, K_GC, "rejected");
        }
        break;
      }
      if (!v->gc_form) {
        ok = sr_setter_ok(st, setae_scene_set_adhesion_schapery(scene, v->p_c), K_P_C, "rejected");
        break;
      }
      rc = setae_scene_set_adhesion_schapery_gc(scene, v->Gc, v->b_adh, v->chi);
      if (rc == SETAE_ERR_INVALID) {
        /* each input is in range, but p_c is not: 1e60 * 1e60 / 1e-60, ... */
        sr_fail(st, rc, st->raw[K_GC].line,
                "[adhesion] Gc: expected values that give a critical pressure "
                "p_c = sqrt(b E_inf Gc / chi) in [" SR_MIN ", " SR_MAX
                "], got Gc = %s, b = %s, chi = %s",
                st->raw[K_GC].seg[0].text, st->raw[K_B_ADH].seg[0].text,
                st->raw[K_CHI].seg[0].text);
        ok = 0;
      } else {
        ok = sr_setter_ok(st, rc, K_GC, "rejected");
      }
      break;
    }
  }
  if (ok && v->strength != SETAE_STRENGTH_UNIFORM)
    ok = sr_setter_ok(st,
                      setae_scene_set_strength(scene, v->strength, v->strength_shape,
                                               v->strength_seed),
                      K_STRENGTH, "rejected");
  ok = ok && sr_setter_ok(st, setae_scene_set_output(scene, v->n, v->t_stop), K_N, "rejected");
  if (ok && v->has_rtol)
    ok = sr_setter_ok(st, setae_scene_set_rtol(scene, v->rtol), K_RTOL, "rejected");
  if (ok) {
    char msg[512] = "";
    setae_scene_fault fault = SETAE_SCENE_FAULT_NONE;
    size_t knot = 0;
    rc = setae_scene_check_fault(scene, &fault, &knot, msg, sizeof msg);
    if (rc != SETAE_OK) check_failed(st, v, rc, fault, knot, msg[0] ? msg : setae_strerror(rc));
    ok = rc == SETAE_OK;
  }
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (ok)
    *out = scene;
  else
    setae_scene_free(&scene);
}
