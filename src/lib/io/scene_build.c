/* scene_build.c: the scene built from validated values through the public setters, with setter and check failures reported at their keys. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "io/scene_reader.h"

/* ---- building the scene ------------------------------------------------------------------- */

/* Reports a setter's failure status rc at the line of key k. Returns 0 if rc failed. */
int sr_setter_ok(load_state *st, int rc, int k, const char *what) {
  if (rc == SETAE_OK) return 1;
  sr_fail(st, rc, st->raw[k].line, "[%s] %s: %s: %s", sr_section_desc[sr_key_desc[k].section].name,
       sr_key_desc[k].name, what, setae_strerror(rc));
  return 0;
}

/* Builds the scene from validated values through the public setters and checks it. On failure
 * records the status and frees everything; on success *out owns the scene. */
void sr_build(load_state *st, const scene_values *v, setae_scene **out) {
  setae_scene *scene = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int rc = setae_scene_create(&scene);
  if (rc != SETAE_OK) {
    sr_fail(st, rc, 0, "cannot create the scene: %s", setae_strerror(rc));
    return;
  }
  rc = v->prony ? setae_material_create_prony(v->g.n, v->g.v, v->taus.v, &m)
                : setae_material_create_standard_solid(v->rho, v->tau, &m);
  int ok = sr_material_ok(st, v, rc);
  ok = ok && sr_setter_ok(st, setae_scene_set_material(scene, m), K_MODEL, "cannot set the material");
  if (ok && !v->fibrillar)
    ok = sr_setter_ok(st, setae_scene_set_winkler(scene, v->k_inf), K_K_INF, "rejected");
  else if (ok && v->from_c0bar)
    ok = sr_setter_ok(st, setae_scene_set_fibrillar_c0bar(scene, v->fib.E_inf, v->c0bar), K_C0BAR,
                   "rejected");
  else if (ok)
    ok = sr_setter_ok(st, setae_scene_set_fibrillar(scene, &v->fib), K_E_INF, "rejected");
  if (ok && v->fibrillar) {
    /* valid inputs can still over- or underflow: 1e300 / 1e-300, b^2 = 0, ... */
    double k = setae_scene_k_inf(scene);
    if (!(isfinite(k) && k > 0)) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[K_E_INF].line,
           "[foundation] E_inf: expected values that give a finite stiffness k_inf = E_inf/c0bar "
           "> 0, got k_inf = %g",
           k);
      ok = 0;
    }
  }
  ok = ok && sr_setter_ok(st, setae_scene_set_sphere(scene, v->R), K_R, "rejected");
  if (ok) {
    setae_control control = v->force ? SETAE_CONTROL_FORCE : SETAE_CONTROL_DISPLACEMENT;
    rc = v->table ? setae_protocol_create_table(control, v->pt.n, v->pt.v, v->pd.v, &p)
                  : setae_protocol_create_step_hold_retract(control, v->v_max, v->t_hold, v->V,
                                                            &p);
    ok = sr_setter_ok(st, rc, K_PTYPE, "cannot create the protocol");
  }
  ok = ok && sr_setter_ok(st, setae_scene_set_protocol(scene, p), K_PTYPE, "cannot set the protocol");
  if (ok) {
    switch (v->law) {
    case SETAE_ADHESION_NONE:
      ok = sr_setter_ok(st, setae_scene_set_adhesion_none(scene), K_LAW, "rejected");
      break;
    case SETAE_ADHESION_SLP:
      ok = sr_setter_ok(st, setae_scene_set_adhesion_slp(scene, v->dl_max), K_DL_MAX, "rejected");
      break;
    case SETAE_ADHESION_PC:
      ok = sr_setter_ok(st, setae_scene_set_adhesion_pc(scene, v->p_c), K_P_C, "rejected");
      break;
    case SETAE_ADHESION_SCHAPERY:
      if (!v->gc_form) {
        ok = sr_setter_ok(st, setae_scene_set_adhesion_schapery(scene, v->p_c), K_P_C, "rejected");
        break;
      }
      rc = setae_scene_set_adhesion_schapery_gc(scene, v->Gc, v->b_adh, v->chi);
      if (rc == SETAE_ERR_INVALID) {
        /* valid inputs can still over- or underflow: 1e300 * 1e300, 1e-300 / 1e300, ... */
        sr_fail(st, rc, st->raw[K_GC].line,
             "[adhesion] Gc: expected values that give a finite critical pressure "
             "p_c = sqrt(b E_inf Gc / chi) > 0, got Gc = %s, b = %s, chi = %s",
             st->raw[K_GC].seg[0].text, st->raw[K_B_ADH].seg[0].text,
             st->raw[K_CHI].seg[0].text);
        ok = 0;
      } else {
        ok = sr_setter_ok(st, rc, K_GC, "rejected");
      }
      break;
    }
  }
  ok = ok && sr_setter_ok(st, setae_scene_set_output(scene, v->n, v->t_stop), K_N, "rejected");
  if (ok && v->has_rtol)
    ok = sr_setter_ok(st, setae_scene_set_rtol(scene, v->rtol), K_RTOL, "rejected");
  if (ok) {
    char msg[512] = "";
    rc = setae_scene_check(scene, msg, sizeof msg);
    const char *why = msg[0] ? msg : setae_strerror(rc);
    if (rc == SETAE_ERR_UNSUPPORTED && v->force && v->table && v->law != SETAE_ADHESION_NONE)
      /* the only combination check rejects for the law: adhesive force-controlled unloading */
      sr_fail(st, rc, st->raw[K_LAW].line,
           "[adhesion] law: expected law = none with a force table that unloads (%s), got '%s'",
           why, st->raw[K_LAW].seg[0].text);
    else if (rc != SETAE_OK)
      sr_fail(st, rc, 0, "scene: %s", why);
    ok = rc == SETAE_OK;
  }
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (ok)
    *out = scene;
  else
    setae_scene_free(&scene);
}
