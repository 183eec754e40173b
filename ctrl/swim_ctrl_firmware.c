/* [controller] kind = firmware: the board decides. It is among the kinds
 * so that a scenario names it as it names the others; it runs only in
 * swim run, whose board in the loop (sitl/) swims with the program itself
 * rather than through this interface, so anything else asking for it is
 * told so. */
#include <stdio.h>

#include "swim_controller.h"

static swim_status firmware_alloc(const swim_ctrl_config *cfg, void **state, char *why,
                                  size_t size)
{
    (void)cfg;
    *state = NULL;
    snprintf(why, size, "kind = firmware runs the board's own program in swim run (the board "
                        "in the loop), not in the host's cycle loop");
    return SWIM_ERR_INVALID;
}

const swim_controller_type swim_ctrl_firmware = {
    "firmware", firmware_alloc, NULL, NULL, NULL, NULL, NULL,
};
