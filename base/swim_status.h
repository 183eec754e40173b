/* Status codes shared by every layer: a function returns one of these and
 * fills its outputs through pointers. */
#ifndef SWIM_STATUS_H
#define SWIM_STATUS_H

typedef enum {
    SWIM_OK = 0,
    SWIM_ERR_INVALID,        /* a parameter or input is out of range */
    SWIM_ERR_STEP_UNDERFLOW, /* the integrator's step fell below round-off */
    SWIM_ERR_NONFINITE,      /* the state or its derivative stopped being finite */
    SWIM_ERR_MAX_STEPS,      /* the step budget ran out */
    SWIM_ERR_CHATTER,        /* the flap switched too often inside one lobe */
    SWIM_ERR_IO,             /* a file could not be read or written */
    SWIM_ERR_NOMEM,
    SWIM_ERR_STOPPED         /* a caller's callback asked to stop */
} swim_status;

const char *swim_status_string(swim_status s);

#endif
