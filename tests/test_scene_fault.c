/* test_scene_fault.c: the private parts the scene reader maps errors with: setae_scene_check_fault
 * (which part and which knot), sr_material_ok (a failed interconversion at the g key), sr_escape
 * (control bytes in messages) and setae_scene_load_mem (the same loader on bytes in memory). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "io/scene_reader.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static void test_check_fault(void) {
  setae_scene *s = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  CHECK(setae_scene_create(&s) == SETAE_OK);
  setae_scene_fault fault = SETAE_SCENE_FAULT_NONE;
  size_t knot = 99;
  CHECK(setae_scene_check_fault(s, &fault, &knot, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(fault == SETAE_SCENE_FAULT_MATERIAL);
  CHECK(setae_material_create_standard_solid(0.5, 1, &m) == SETAE_OK);
  CHECK(setae_scene_set_material(s, m) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &fault, &knot, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(fault == SETAE_SCENE_FAULT_FOUNDATION);
  CHECK(setae_scene_set_winkler(s, 1) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &fault, &knot, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(fault == SETAE_SCENE_FAULT_PUNCH);
  CHECK(setae_scene_set_sphere(s, 1) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &fault, &knot, NULL, 0) == SETAE_ERR_INVALID);
  CHECK(fault == SETAE_SCENE_FAULT_PROTOCOL);
  /* reloads at knot 4 (0-based): 0, 0.1, 0.1, 0.05 | 0.07 */
  const double t[] = {0, 1, 2, 3, 4, 5}, v[] = {0, 0.1, 0.1, 0.05, 0.07, 0};
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 6, t, v, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  char msg[256];
  CHECK(setae_scene_check_fault(s, &fault, &knot, msg, sizeof msg) == SETAE_ERR_UNSUPPORTED);
  CHECK(fault == SETAE_SCENE_FAULT_KNOT && knot == 4);
  CHECK(setae_scene_check(s, NULL, 0) == SETAE_ERR_UNSUPPORTED); /* the public face agrees */
  setae_protocol_free(&p);
  const double v2[] = {0, 0.1, 0.1, 0.05, 0.05, 0};
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 6, t, v2, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(s, p) == SETAE_OK);
  CHECK(setae_scene_check_fault(s, &fault, &knot, msg, sizeof msg) == SETAE_OK);
  CHECK(fault == SETAE_SCENE_FAULT_NONE && msg[0] == '\0');
  setae_protocol_free(&p);
  setae_material_free(&m);
  setae_scene_free(&s);
}

/* A spectrum whose interconversion fails is reported at the g key (rho for the standard solid),
 * never at the model key. */
static void test_material_ok(void) {
  char err[512];
  load_state st;
  memset(&st, 0, sizeof st);
  st.path = "x.ini";
  st.err = err;
  st.errlen = sizeof err;
  st.raw[K_MODEL].line = 2;
  st.raw[K_G].line = 3;
  st.raw[K_TAU].line = 5;
  scene_values v;
  memset(&v, 0, sizeof v);
  v.prony = 1;
  CHECK(sr_material_ok(&st, &v, SETAE_OK) == 1 && st.status == SETAE_OK);
  CHECK(sr_material_ok(&st, &v, SETAE_ERR_ROOT) == 0 && st.status == SETAE_ERR_ROOT);
  CHECK(strstr(err, "x.ini:3: [material] g: expected a spectrum whose creep function can be "
                    "computed (with tau on line 5): the relaxation-to-creep interconversion "
                    "failed") == err);
  st.status = SETAE_OK;
  v.prony = 0;
  st.raw[K_RHO].line = 4;
  CHECK(sr_material_ok(&st, &v, SETAE_ERR_ROOT) == 0);
  CHECK(strstr(err, "x.ini:4: [material] rho: ") == err);
}

static void test_escape(void) {
  char buf[16];
  CHECK(sr_escape(buf, sizeof buf, "a\tb\nc\x7f") == 11); /* setae_escape's forms */
  CHECK(strcmp(buf, "a\\tb\\nc\\x7f") == 0);
  CHECK(sr_escape(buf, 5, "ab\x01") == 4 && strcmp(buf, "a...") == 0); /* never half an escape */
  CHECK(sr_escape(buf, sizeof buf, "\xc3\xa9 ok") == 5);             /* UTF-8 passes */
  CHECK(sr_escape(buf, 0, "x") == 0);
}

/* The memory loader gives what the file loader gives, NUL bytes included. */
static void test_load_mem(void) {
  const char good[] = "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n[foundation]\n"
                      "type = winkler\nk_inf = 2\n[punch]\nshape = sphere\nR = 10\n[protocol]\n"
                      "type = step-hold-retract\ndelta_max = 0.1\nt_hold = 1\nV = 0.01\n"
                      "[adhesion]\nlaw = none\n[output]\nn = 50";
  setae_scene *s = NULL;
  char err[512];
  CHECK(setae_scene_load_mem("mem.ini", good, sizeof good - 1, &s, err, sizeof err) == SETAE_OK);
  CHECK(s != NULL);
  if (s) CHECK(setae_scene_k_inf(s) == 2.0);
  setae_scene_free(&s);
  /* the same bytes with a NUL in line 7: the buffer is not a C string */
  char bad[sizeof good];
  memcpy(bad, good, sizeof good);
  bad[strstr(good, "k_inf = 2") - good + 9] = '\0';
  CHECK(setae_scene_load_mem("mem.ini", bad, sizeof good - 1, &s, err, sizeof err) ==
        SETAE_ERR_PARSE);
  CHECK(s == NULL);
  CHECK(strstr(err, "mem.ini:7: ") == err && strstr(err, "NUL byte 0x00 at column 10") != NULL);
  CHECK(setae_scene_load_mem("empty", NULL, 0, &s, err, sizeof err) == SETAE_ERR_PARSE);
  CHECK(strstr(err, "empty:1: [material]: missing required section") == err);
  CHECK(setae_scene_load_mem(NULL, good, 1, &s, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_load_mem("x", NULL, 1, &s, err, sizeof err) == SETAE_ERR_INVALID);
}

int main(void) {
  test_check_fault();
  test_material_ok();
  test_escape();
  test_load_mem();
  CHECK_DONE();
}
