/* The table of controller kinds, and every kind's settings in its slot:
 * the one file that names each kind (a kind's own file uses only the
 * controller interface). */
#include "swim_controller.h"

#include <string.h>

const swim_controller_type *const swim_controller_types[SWIM_CTRL_KINDS + 1] = {
    &swim_ctrl_open, &swim_ctrl_pid, &swim_ctrl_mpc, &swim_ctrl_table, NULL,
};
const swim_names swim_controller_names = SWIM_NAMES_OF_POINTERS(swim_controller_types);

const swim_controller_type *swim_controller_type_find(const char *name)
{
    return swim_names_find(&swim_controller_names, name);
}

static int kind_index(const swim_controller_type *type)
{
    return (int)swim_names_index_of(&swim_controller_names, type);
}

void *swim_ctrl_settings_of(swim_ctrl_settings *s, const swim_controller_type *type)
{
    int k = kind_index(type);
    return k < 0 || type->settings_size == 0 ? NULL : s->slot[k];
}

const void *swim_ctrl_settings_get(const swim_ctrl_settings *s, const swim_controller_type *type)
{
    return swim_ctrl_settings_of((swim_ctrl_settings *)s, type);
}

void swim_ctrl_settings_default(swim_ctrl_settings *s)
{
    memset(s, 0, sizeof *s);
    for (int k = 0; k < SWIM_CTRL_KINDS; k++)
        if (swim_controller_types[k]->settings_size)
            swim_controller_types[k]->settings_default(s->slot[k]);
}

int swim_ctrl_compensates_current(const swim_ctrl_settings *s, const swim_controller_type *type)
{
    const swim_ctrl_mpc_settings *m = type == &swim_ctrl_mpc ? swim_ctrl_settings_get(s, type)
                                                              : NULL;
    return m && m->estimator.enabled;
}
