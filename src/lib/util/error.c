/* error.c: message table generated from the one status list in setae/error.h. */
#include "setae/error.h"

const char *setae_strerror(int status) {
  switch (status) {
#define SETAE_X_CASE(name, value, msg)                                         \
  case value:                                                                  \
    return msg;
    SETAE_STATUS_LIST(SETAE_X_CASE)
#undef SETAE_X_CASE
  default:
    return "unknown status";
  }
}
