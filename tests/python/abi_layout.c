/* abi_layout.c: the size and field offsets of every struct the Python binding declares in its
 * cffi cdef (python/setae/_lib.py), as the C compiler lays them out from the public headers, one
 * "STRUCT FIELD OFFSET" line per field and "STRUCT sizeof SIZE" per struct.
 * tests/python/test_setae.py compares them with cffi's layout, so a header change that the cdef
 * does not follow fails a test instead of reading the wrong bytes. */
#include <stddef.h>
#include <stdio.h>

#include "setae/discrete.h"
#include "setae/fit.h"
#include "setae/formulas.h"
#include "setae/io.h"
#include "setae/solver.h"

#define SZ(T) printf(#T " sizeof %zu\n", sizeof(T))
#define OF(T, f) printf(#T " " #f " %zu\n", offsetof(T, f))

int main(void) {
  SZ(setae_row); OF(setae_row, t); OF(setae_row, delta); OF(setae_row, a); OF(setae_row, Q);
  OF(setae_row, phase); OF(setae_row, is_event);
  SZ(setae_pressure_row); OF(setae_pressure_row, p);
  SZ(setae_discrete_row); OF(setae_discrete_row, Q); OF(setae_discrete_row, n_attached);
  OF(setae_discrete_row, is_event);
  SZ(setae_pillar_row); OF(setae_pillar_row, delta); OF(setae_pillar_row, state);
  OF(setae_pillar_row, strength);
  SZ(setae_formula_row); OF(setae_formula_row, value); OF(setae_formula_row, predicted);
  OF(setae_formula_row, verdict); OF(setae_formula_row, reason);
  SZ(setae_summary_visitor); OF(setae_summary_visitor, ctx);
  SZ(setae_curve); OF(setae_curve, n); OF(setae_curve, sigma); OF(setae_curve, x_unit);
  OF(setae_curve, Q_unit);
  SZ(setae_fit_set);
  SZ(setae_scene_fit_options); OF(setae_scene_fit_options, weights);
  OF(setae_scene_fit_options, edge_factor); OF(setae_scene_fit_options, threads);
  SZ(setae_scene_fit_result); OF(setae_scene_fit_result, se); OF(setae_scene_fit_result, corr);
  OF(setae_scene_fit_result, sv_ratio); OF(setae_scene_fit_result, rms_set);
  OF(setae_scene_fit_result, weights); OF(setae_scene_fit_result, converged);
  OF(setae_scene_fit_result, message); OF(setae_scene_fit_result, est_run_seconds);
  OF(setae_scene_fit_result, seed); OF(setae_scene_fit_result, misfit);
  OF(setae_scene_fit_result, sign_cosine); OF(setae_scene_fit_result, sign_message);
  SZ(setae_fit_data); OF(setae_fit_data, E2); OF(setae_fit_data, x_name);
  OF(setae_fit_data, x_scale); OF(setae_fit_data, columns); OF(setae_fit_data, shear);
  OF(setae_fit_data, nu);
  SZ(setae_fit_options);
  SZ(setae_fit_result); OF(setae_fit_result, n); OF(setae_fit_result, g);
  OF(setae_fit_result, worst_value); OF(setae_fit_result, refined); OF(setae_fit_result, tau_lo);
  OF(setae_fit_result, E_inf_extrapolated); OF(setae_fit_result, misfit);
  OF(setae_fit_result, lag1_z);
  return 0;
}
