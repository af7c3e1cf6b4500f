/* summary_kv.h: the key = value lines of the summaries (private; io/summary_kv.c), shared by
 * the homogenized (output.c) and the discrete (output_discrete.c) summaries. */
#ifndef SETAE_IO_SUMMARY_KV_H
#define SETAE_IO_SUMMARY_KV_H

#include <stdio.h>

#include "setae/material.h"

#include "setae/io.h"

/* One key to the visitor: a number, an integer, a text. */
void setae_kv(const setae_summary_visitor *f, const char *key, double v);
void setae_kl(const setae_summary_visitor *f, const char *key, long v);
void setae_ks(const setae_summary_visitor *f, const char *key, const char *v);
/* The visitor that prints "key = v" lines to f (%.10g, "nan"); ctx is the FILE. */
setae_summary_visitor setae_kv_file(FILE *f);
/* tau_R for the dimensionless groups: the g-weighted mean relaxation time sum g tau / sum g
 * (equal to tau for the standard solid; NaN for an elastic material). */
double setae_tau_R_of(const setae_material *m);

/* issue 21: unit_length, unit_force, unit_time and unit_stress (force/length^2) of a scene whose
 * units are named ([units]); nothing for consistent, unnamed units. */
struct setae_scene;
void setae_kv_units(const setae_summary_visitor *f, const struct setae_scene *sc);

/* issue 21: the homogenized model's own conditions (paper Section 6: an apparent contact much
 * larger than the periodic cell, with many pillars in it, and a shallow punch, R >> the cell's
 * size sqrt(A_e/pi), so that the pillars do not bend; Section 3, eq. 11: relatively long
 * cylindrical pillars, lambda_f = pi b^2 (1 - nu^2)/l) checked on a fibrillar foundation given by
 * its geometry, with these thresholds (validation/README.md, "Issue 21: validity notes"):
 *   a_m/spacing >= SETAE_VALID_A_SPACING, l/b >= SETAE_VALID_L_B,
 *   R/sqrt(A_e/pi) >= SETAE_VALID_R_CELL.
 * Each broken one is a clause "a_m/spacing = 3.2 < 10 (...)"; the clauses joined by "; " into
 * buf (len bytes). Returns the number of broken conditions (0: buf ""). a_m: the contact radius at
 * t_m (the largest of the run), NaN to skip that condition. */
#define SETAE_VALID_A_SPACING 10.0
#define SETAE_VALID_L_B 4.0
#define SETAE_VALID_R_CELL 10.0
int setae_validity_notes(const struct setae_scene *sc, double a_m, char *buf, size_t len);
/* The "warning" key of the summary when setae_validity_notes finds a broken condition. */
void setae_kv_validity(const setae_summary_visitor *f, const struct setae_scene *sc, double a_m);

#endif
