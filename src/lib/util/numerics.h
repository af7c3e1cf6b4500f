/* numerics.h: process-wide set-up of the numerical libraries setae calls (private). */
#ifndef SETAE_NUMERICS_H
#define SETAE_NUMERICS_H

/* Turns GSL's default error handler (which aborts the process) off, so that every GSL failure
 * comes back as a status that setae checks. Done once (pthread_once), so it is safe to call from
 * several threads; called by every public entry point that may reach GSL (material creation,
 * solver and reference runs, the exact solution). */
void setae_numerics_init(void);

/* setae_numerics_init, and FFTW's planner made thread-safe (fftw_make_planner_thread_safe): FFTW's
 * plan creation and destruction touch the planner's global state, and only fftw_execute is
 * thread-safe by itself. Done once. */
void setae_numerics_threads_init(void);

/* FFTW's threads initialised once (fftw_init_threads) and the plans made from now on allowed k
 * threads (fftw_plan_with_nthreads); the planner is made thread-safe first. 0, or -1 when
 * fftw_init_threads failed. */
int setae_numerics_fft_threads(int k);

/* setae_numerics_threads_init, then FFTW's process-wide mutex: held around every FFTW call that
 * is not fftw_execute (plan creation and destruction, wisdom import and export,
 * fftw_plan_with_nthreads), so that runs on threads of the caller's own (a user's thread pool, a
 * Python binding) are safe with no set-up call first. */
void setae_fftw_lock(void);
void setae_fftw_unlock(void);

#endif
