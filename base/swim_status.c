/* The status codes' messages. */
#include "swim_status.h"

const char *swim_status_string(swim_status s)
{
    switch (s) {
    case SWIM_OK: return "ok";
    case SWIM_ERR_INVALID: return "invalid input";
    case SWIM_ERR_STEP_UNDERFLOW: return "step size underflow";
    case SWIM_ERR_NONFINITE: return "non-finite state";
    case SWIM_ERR_MAX_STEPS: return "step budget exhausted";
    case SWIM_ERR_CHATTER: return "flap switch chattering";
    case SWIM_ERR_IO: return "input/output error";
    case SWIM_ERR_NOMEM: return "out of memory";
    case SWIM_ERR_STOPPED: return "stopped by its caller";
    }
    return "unknown status";
}
