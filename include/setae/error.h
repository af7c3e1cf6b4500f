/* setae/error.h: the one list of setae status codes and their messages. */
#ifndef SETAE_ERROR_H
#define SETAE_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

/* X(name, value, message). 0 is success, negative values are failures.
 * The enum and the message table are both generated from this list. */
#define SETAE_STATUS_LIST(X)                                                   \
  X(SETAE_OK, 0, "success")                                                    \
  X(SETAE_ERR_NOMEM, -1, "out of memory")                                      \
  X(SETAE_ERR_INVALID, -2, "invalid argument")                                 \
  X(SETAE_ERR_ROOT, -3, "root bracketing or root solve failed")                \
  X(SETAE_ERR_IO, -4, "file could not be opened, read or written")             \
  X(SETAE_ERR_PARSE, -5, "scene file is malformed")                            \
  X(SETAE_ERR_SOLVER, -6, "numerical solve failed")                            \
  X(SETAE_ERR_UNSUPPORTED, -7, "combination of options is not supported")      \
  X(SETAE_ERR_STATE, -8, "object is not in a state that allows this call")

typedef enum {
#define SETAE_X_ENUM(name, value, msg) name = value,
  SETAE_STATUS_LIST(SETAE_X_ENUM)
#undef SETAE_X_ENUM
} setae_status;

/* Static message for a status code; never NULL ("unknown status" otherwise). */
const char *setae_strerror(int status);

#ifdef __cplusplus
}
#endif
#endif
