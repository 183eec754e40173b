/* [controller] kind = table: the exported table run by the firmware's own
 * lookup (firmware/swim_fw.c compiled on the host), in q15 or float as the
 * table says, with the heading error quantised as the board would. */
#ifndef SWIM_TABLE_CONTROLLER_H
#define SWIM_TABLE_CONTROLLER_H

#include "swim_loop.h"
#include "swim_scenario.h"
#include "swim_table_gen.h"

/* Loads sc->table_path (checked against the scenario's robot and servo)
 * and fills out; returns an exit code. The loaded table stays alive until
 * swim_cli_table_controller_free. */
int swim_cli_table_controller(const char *cmd, const swim_scenario *sc,
                              swim_ctrl_external *out);
void swim_cli_table_controller_free(swim_ctrl_external *c);

/* The same from a table in memory, quantised to q15 as swim export does
 * (for campaigns); SWIM_ERR_NOMEM on failure. */
swim_status swim_table_controller_from(const swim_table *t, swim_ctrl_external *out);

#endif
