/* version.c: the library's version (setae/version.h, generated from the project version). */
#include "setae/version.h"

const char *setae_version(void) { return SETAE_VERSION_STRING; }
int setae_version_number(void) { return SETAE_VERSION_NUMBER; }
