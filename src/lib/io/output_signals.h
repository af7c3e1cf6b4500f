/* output_signals.h: private: the signals an output transaction guards (setae/io.h), blocked on
 * the calling thread around a change a handler must not see half made, or in threads that must
 * leave those signals to the main one. */
#ifndef SETAE_OUTPUT_SIGNALS_H
#define SETAE_OUTPUT_SIGNALS_H

#include <signal.h>

void setae_output_block_signals(sigset_t *old);
void setae_output_restore_signals(const sigset_t *old);

#endif
