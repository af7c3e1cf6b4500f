/* summary_json.c: the summaries as one JSON object (setae/io.h), built with cJSON from the same
 * visitor that prints the key = value lines. */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "setae/error.h"
#include "setae/io.h"
#include "util/fault.h"

struct setae_json {
  cJSON *root; /* the object, its members in the order they were added */
  int nomem;   /* an add ran out of memory: the object is incomplete */
};

int setae_json_create(setae_json **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  setae_json *j = setae_calloc(1, sizeof *j);
  if (!j) return SETAE_ERR_NOMEM;
  j->root = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : cJSON_CreateObject();
  if (!j->root) {
    free(j);
    return SETAE_ERR_NOMEM;
  }
  *out = j;
  return SETAE_OK;
}

void setae_json_free(setae_json **j) {
  if (!j || !*j) return;
  cJSON_Delete((*j)->root);
  free(*j);
  *j = NULL;
}

/* Appends ITEM (NULL: its creation failed) as KEY; an allocation failure is remembered. A key
 * given again (a second warning, one fitted_scene per scene) becomes one array of its values in
 * the order given, at the place of its first: an object never holds a key twice. */
static void add(setae_json *j, const char *key, cJSON *item) {
  cJSON *old = item ? cJSON_GetObjectItemCaseSensitive(j->root, key) : NULL;
  if (old && !cJSON_IsArray(old)) {
    /* [first value], in the first's place (the replacement frees old, so a copy goes in) */
    cJSON *arr = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : cJSON_CreateArray();
    cJSON *first = arr ? cJSON_Duplicate(old, 1) : NULL;
    int ok = first != NULL;
    if (ok && !cJSON_AddItemToArray(arr, first)) {
      cJSON_Delete(first);
      ok = 0;
    }
    if (ok && !cJSON_ReplaceItemInObjectCaseSensitive(j->root, key, arr)) ok = 0;
    if (!ok) {
      cJSON_Delete(arr); /* with first in it, when it went in */
      cJSON_Delete(item);
      j->nomem = 1;
      return;
    }
  }
  if (item && (old = cJSON_GetObjectItemCaseSensitive(j->root, key)) && cJSON_IsArray(old)) {
    if (!cJSON_AddItemToArray(old, item)) {
      cJSON_Delete(item);
      j->nomem = 1;
    }
    return;
  }
  if (!item || setae_fault_fire(SETAE_FAULT_ALLOC) || !cJSON_AddItemToObject(j->root, key, item)) {
    cJSON_Delete(item);
    j->nomem = 1;
  }
}

/* v as the shortest of %.15g, %.16g, %.17g that reads back as v (%.17g always does), with the
 * decimal point '.' whatever the locale, and ".0" added to an integral-looking value, so that a
 * number key is a JSON number with a fraction or an exponent in every run ("1.0", "-0.0",
 * "1e+300"), never one a reader takes for an integer. v finite; buf of 40 bytes. */
static void format_double(char *buf, size_t len, double v) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, len, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  const char *dp = localeconv()->decimal_point;
  char *p = dp && dp[0] && strcmp(dp, ".") ? strstr(buf, dp) : NULL;
  if (p) { /* a locale's (possibly multibyte) decimal point becomes '.' */
    size_t n = strlen(dp);
    *p = '.';
    memmove(p + 1, p + n, strlen(p + n) + 1);
  }
  if (!strpbrk(buf, ".eE")) strncat(buf, ".0", len - strlen(buf) - 1);
}

static void json_number(void *ctx, const char *key, double v) {
  setae_json *j = ctx;
  if (!j) return;
  char buf[40];
  cJSON *item = NULL;
  if (!setae_fault_fire(SETAE_FAULT_ALLOC)) {
    if (isfinite(v)) {
      format_double(buf, sizeof buf, v);
      item = cJSON_CreateRaw(buf);
    } else {
      item = cJSON_CreateNull(); /* NaN: does not apply (and never inf as a number) */
    }
  }
  add(j, key, item);
}

static void json_integer(void *ctx, const char *key, long v) {
  setae_json *j = ctx;
  if (!j) return;
  char buf[32];
  snprintf(buf, sizeof buf, "%ld", v); /* exact for every long, not rounded to a double */
  add(j, key, setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : cJSON_CreateRaw(buf));
}

static void json_text(void *ctx, const char *key, const char *v) {
  setae_json *j = ctx;
  if (!j) return;
  /* escaped as on the key = value line: valid UTF-8, no control byte; 4 bytes per byte fit */
  size_t n = v ? strlen(v) : 0, len = 4 * n + 8;
  char *buf = n < ((size_t)-1 - 8) / 4 ? setae_malloc(len) : NULL;
  cJSON *item = NULL;
  if (buf) {
    setae_escape(buf, len, v);
    item = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : cJSON_CreateString(buf);
    free(buf);
  }
  add(j, key, item);
}

setae_summary_visitor setae_json_visitor(setae_json *j) {
  setae_summary_visitor v = {json_number, json_integer, json_text, j};
  return v;
}

int setae_json_print(const setae_json *j, char **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!j) return SETAE_ERR_INVALID;
  if (j->nomem) return SETAE_ERR_NOMEM;
  char *text = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : cJSON_PrintUnformatted(j->root);
  if (!text) return SETAE_ERR_NOMEM;
  /* a copy from malloc, so that free() is right whatever allocator cJSON was given */
  size_t n = strlen(text) + 1;
  char *copy = setae_malloc(n);
  if (copy) memcpy(copy, text, n);
  cJSON_free(text);
  if (!copy) return SETAE_ERR_NOMEM;
  *out = copy;
  return SETAE_OK;
}

/* The JSON text of what visit(scene, obj, visitor) gives. */
typedef void (*visit_fn)(const setae_scene *, const void *, const setae_summary_visitor *);

static void visit_homogenized(const setae_scene *sc, const void *s, const setae_summary_visitor *v) {
  setae_summary_visit(sc, s, v);
}
static void visit_discrete(const setae_scene *sc, const void *d, const setae_summary_visitor *v) {
  setae_discrete_summary_visit(sc, d, v);
}

static int summary_json(const setae_scene *scene, const void *obj, visit_fn visit, char **out) {
  setae_json *j = NULL;
  int st = setae_json_create(&j);
  if (st) return st;
  setae_summary_visitor v = setae_json_visitor(j);
  visit(scene, obj, &v);
  st = setae_json_print(j, out);
  setae_json_free(&j);
  return st;
}

int setae_summary_json(const setae_scene *scene, const setae_solver *s, char **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!scene || !s) return SETAE_ERR_INVALID;
  if (!setae_solver_summary(s) || !setae_solver_rows(s)) return SETAE_ERR_STATE;
  return summary_json(scene, s, visit_homogenized, out);
}

int setae_discrete_summary_json(const setae_scene *scene, const setae_discrete *d, char **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!scene || !d) return SETAE_ERR_INVALID;
  if (!setae_discrete_get_summary(d)) return SETAE_ERR_STATE;
  return summary_json(scene, d, visit_discrete, out);
}
