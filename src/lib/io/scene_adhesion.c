/* scene_adhesion.c: the [adhesion] section: the law and its constants. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* [adhesion]: law = none | slp (dl_max >= 0) | pc (p_c > 0) | schapery (p_c > 0, or Gc > 0,
 * b > 0 and chi > 0 [length^2] instead of p_c; the Gc form needs the fibrillar foundation). */
int sr_read_adhesion(load_state *st, scene_values *v) {
  static const char *const laws[] = {"none", "slp", "pc", "schapery"};
  static const setae_adhesion_law law_ids[] = {SETAE_ADHESION_NONE, SETAE_ADHESION_SLP,
                                               SETAE_ADHESION_PC, SETAE_ADHESION_SCHAPERY};
  static const int all_keys[] = {K_DL_MAX, K_P_C, K_GC, K_B_ADH, K_CHI};
  static const int pc_keys[] = {K_DL_MAX, K_GC, K_B_ADH, K_CHI}; /* not used by law = pc */
  static const int gc_keys[] = {K_GC, K_B_ADH, K_CHI};
  const size_t n_gc = sizeof gc_keys / sizeof gc_keys[0];
  if (!sr_section_present(st, SEC_ADHESION) || !sr_require(st, K_LAW, "")) return 0;
  int l = sr_choice(st, K_LAW, laws, 4, "'none', 'slp', 'pc' or 'schapery'");
  if (l < 0) return 0;
  v->law = law_ids[l];
  switch (v->law) {
  case SETAE_ADHESION_NONE:
    return sr_forbid_any(st, all_keys, sizeof all_keys / sizeof all_keys[0], K_LAW);
  case SETAE_ADHESION_SLP:
    return sr_forbid_any(st, all_keys + 1, sizeof all_keys / sizeof all_keys[0] - 1, K_LAW) &&
           sr_require(st, K_DL_MAX, " for law = slp") &&
           sr_scalar_number(st, K_DL_MAX, RANGE_SCALE0, &v->dl_max);
  case SETAE_ADHESION_PC:
    return sr_forbid_any(st, pc_keys, sizeof pc_keys / sizeof pc_keys[0], K_LAW) &&
           sr_require(st, K_P_C, " for law = pc") &&
           sr_scalar_number(st, K_P_C, RANGE_SCALE, &v->p_c);
  case SETAE_ADHESION_SCHAPERY: break;
  }
  if (!sr_forbid(st, K_DL_MAX, K_LAW)) return 0;
  /* p_c and Gc, b, chi exclude each other: whichever comes second is the one in error */
  int g = sr_first_present(st, gc_keys, n_gc);
  int pcline = st->raw[K_P_C].line;
  if (pcline && g >= 0) {
    if (st->raw[g].line < pcline)
      sr_fail(st, SETAE_ERR_PARSE, pcline,
              "[adhesion] p_c: key not used when Gc, b or chi is given (%s on line %d)",
              sr_key_desc[g].name, st->raw[g].line);
    else /* g is the earliest of Gc, b, chi, and all of them come after p_c */
      sr_fail(st, SETAE_ERR_PARSE, st->raw[g].line,
              "[adhesion] %s: key not used when p_c is given (line %d)", sr_key_desc[g].name,
              pcline);
    return 0;
  }
  if (pcline) return sr_scalar_number(st, K_P_C, RANGE_SCALE, &v->p_c);
  if (g < 0) {
    sr_fail(st, SETAE_ERR_PARSE, st->section_line[SEC_ADHESION],
            "[adhesion] p_c: missing required key for law = schapery (or Gc, b and chi)");
    return 0;
  }
  const char *when = " for law = schapery (unless p_c is given)";
  if (!sr_require(st, K_GC, when) || !sr_require(st, K_B_ADH, when) || !sr_require(st, K_CHI, when))
    return 0;
  if (!v->fibrillar) {
    const char *text = sr_scalar_text(st, K_GC);
    if (!text) return 0;
    sr_fail(st, SETAE_ERR_PARSE, st->raw[K_GC].line,
            "[adhesion] Gc: expected p_c with a Winkler foundation (Gc, b and chi need E_inf: use "
            "type = fibrillar), got '%s'",
            text);
    return 0;
  }
  v->gc_form = 1;
  return sr_scalar_number(st, K_GC, RANGE_SCALE, &v->Gc) &&
         sr_scalar_number(st, K_B_ADH, RANGE_SCALE, &v->b_adh) &&
         sr_scalar_number(st, K_CHI, RANGE_SCALE, &v->chi);
}
