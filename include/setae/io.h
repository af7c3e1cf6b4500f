/* setae/io.h: scene files (INI, parsed with libinih), CSV output and the key = value summary. */
#ifndef SETAE_IO_H
#define SETAE_IO_H

#include <stddef.h>
#include <stdio.h>

#include "setae/scene.h"
#include "setae/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The number grammar of every setae input (scene files and command-line values): one decimal
 * floating-point number [+-]digits[.digits][(e|E)[+-]digits], surrounding whitespace allowed.
 * NaN, infinities and values outside the range of double (overflow, or underflow to a
 * subnormal or zero) give SETAE_NUMBER_NONFINITE; anything else that is not exactly one number
 * (empty, '1.2.3', '1e', hex, trailing text) gives SETAE_NUMBER_MALFORMED. *out is written only
 * on SETAE_NUMBER_OK. */
typedef enum {
  SETAE_NUMBER_OK = 0,
  SETAE_NUMBER_MALFORMED = 1,
  SETAE_NUMBER_NONFINITE = 2
} setae_number_status;
setae_number_status setae_parse_number(const char *text, double *out);

/* Reads a scene file. On failure returns SETAE_ERR_IO / SETAE_ERR_PARSE / SETAE_ERR_INVALID /
 * SETAE_ERR_UNSUPPORTED (a combination the solver cannot do), or a setter's status, and
 * writes one line "FILE:LINE: [section] key: what was expected" into err. *out is owned by the
 * caller (setae_scene_free). */
int setae_scene_load(const char *path, setae_scene **out, char *err, size_t errlen);

/* Reads the [material] section of FILE (a material file, or a whole scene file whose other
 * sections are checked for syntax only), with the same one-line errors. *out is the caller's. */
int setae_material_load(const char *path, setae_material **out, char *err, size_t errlen);

/* Writes t,delta,a,Q,phase with a header. Written to a temporary file and renamed, so a failed
 * write leaves nothing behind. */
int setae_write_csv(const char *path, const setae_solver *s, char *err, size_t errlen);

/* Writes t,r,p (the pressure profiles asked for with setae_solver_set_pressure_times), with the
 * same temporary-file-and-rename rule. */
int setae_write_pressure_csv(const char *path, const setae_solver *s, char *err, size_t errlen);

/* key = value lines: the scene's derived parameters, the events and the solver statistics. */
void setae_print_summary(FILE *f, const setae_scene *scene, const setae_solver *s);

#ifdef __cplusplus
}
#endif
#endif
