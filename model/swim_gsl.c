/* GSL's error handler, off while the library calls GSL. */
#include "swim_gsl.h"

#include <gsl/gsl_errno.h>
#include <pthread.h>

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static int depth;
static gsl_error_handler_t *saved;

void swim_gsl_enter(void)
{
    pthread_mutex_lock(&lock);
    if (depth++ == 0)
        saved = gsl_set_error_handler_off();
    pthread_mutex_unlock(&lock);
}

void swim_gsl_leave(void)
{
    pthread_mutex_lock(&lock);
    if (depth > 0 && --depth == 0)
        gsl_set_error_handler(saved);
    pthread_mutex_unlock(&lock);
}
