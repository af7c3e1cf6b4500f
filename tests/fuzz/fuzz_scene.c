/* fuzz_scene.c: libFuzzer target for the scene loader. Each input is a scene file's bytes, loaded
 * through setae_scene_load_mem (the code setae_scene_load runs on a file). It must never crash,
 * hang or leak (ASan, UBSan), and it aborts on a broken contract: a success without a scene or
 * with a scene that setae_scene_check refuses, a failure that leaves a scene behind, or a message
 * that is not one printable line "fuzz.ini:LINE: ..." (LINE >= 1; no line only for I/O and
 * memory failures). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_load.h"
#include "setae/error.h"
#include "setae/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Prints why and the message, then aborts (libFuzzer saves the input as a crash). */
static void broken(const char *why, const char *err) {
  fprintf(stderr, "fuzz_scene: %s: \"%s\"\n", why, err ? err : "");
  abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char name[] = "fuzz.ini";
  char err[512];
  memset(err, 'x', sizeof err); /* the loader must terminate whatever it writes */
  setae_scene *s = NULL;
  int rc = setae_scene_load_mem(name, data, size, &s, err, sizeof err);
  if (memchr(err, '\0', sizeof err) == NULL) broken("message not terminated", NULL);
  if (rc == SETAE_OK) {
    if (!s) broken("success without a scene", err);
    if (setae_scene_check(s, NULL, 0) != SETAE_OK) broken("loaded scene fails the check", err);
    setae_scene_free(&s);
    return 0;
  }
  if (s) broken("failure with a scene left behind", err);
  for (const unsigned char *c = (const unsigned char *)err; *c; c++)
    if (*c < 0x20 || *c == 0x7F) broken("control byte in the message", err);
  size_t n = strlen(name);
  if (strncmp(err, name, n) != 0 || err[n] != ':') broken("message does not name the file", err);
  if (rc == SETAE_ERR_NOMEM || rc == SETAE_ERR_IO) return 0;
  char *end = NULL;
  long line = strtol(err + n + 1, &end, 10);
  if (end == err + n + 1 || line < 1 || end[0] != ':' || end[1] != ' ')
    broken("message does not name a line >= 1", err);
  return 0;
}
