/* GSL reports errors to one process-wide handler, whose default aborts the
 * program. The library's own calls into GSL run with the handler off, so
 * that GSL's status comes back instead, and the caller's handler is put
 * back afterwards: a program (a test, a benchmark, a user's) that links
 * the library keeps its own. Calls nest and may come from several threads
 * at once: the handler is switched only by the outermost enter and leave,
 * under a lock. */
#ifndef SWIM_GSL_H
#define SWIM_GSL_H

void swim_gsl_enter(void);
void swim_gsl_leave(void);

#endif
