/* The parts a scenario is assembled from, each bound to its field, the
 * sections in the reference's order, the scenario's own keys of
 * [controller], and every part's defaults. */
#include "swim_scenario_parts.h"

#include <stdio.h>
#include <string.h>

/* ---- the scenario's own keys of [controller] ------------------------------ */

static const swim_run_kind run_kinds[] = {
    {"open", &swim_ctrl_open, "model"},   {"pid", &swim_ctrl_pid, "model"},
    {"mpc", &swim_ctrl_mpc, "model"},     {"table", &swim_ctrl_table, "model"},
    {"firmware", NULL, "board"},
};
const swim_names swim_run_kinds = SWIM_NAMES(run_kinds);

/* A path in the file is the file's: relative to its folder (one on the
 * command line is relative to where the command runs); where it was named,
 * for an error about the file it names. */
static swim_status path_key(const swim_ini_entry *e, char *out, size_t size, char *where,
                            char *why, size_t why_size)
{
    swim_ini_where(e, where, SWIM_ORIGIN_MAX);
    if (swim_ini_path(e, e->value, out, size) == 0)
        return SWIM_OK;
    snprintf(why, why_size, "the path must be 1..%zu characters", size - 1);
    return SWIM_ERR_INVALID;
}

static swim_status table_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_scenario *sc = obj;
    return path_key(e, sc->table_path, sizeof sc->table_path, sc->table_where, why, size);
}

static swim_status firmware_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_scenario *sc = obj;
    return path_key(e, sc->firmware_path, sizeof sc->firmware_path, sc->firmware_where, why,
                    size);
}

static const swim_custom_key controller_custom[] = {
    {"table", table_key, "path", "", "",
     "kind = table (and a firmware's identity): swim export's header", 0},
    {"firmware", firmware_key, "path", "", "", "kind = firmware: the Uno program (make firmware)",
     0}};
static const swim_key controller_keys[] = {
    SWIM_KEY_N("kind", offsetof(swim_scenario, kind), &swim_run_kinds,
               "the controller (firmware: the board's program decides)"),
};
static const swim_key_table controller_key_table = SWIM_KEY_TABLE(controller_keys);
static const swim_section_part controller_part = {"controller", &controller_key_table,
                                                  SWIM_CUSTOM_KEYS(controller_custom), NULL,
                                                  NULL};

/* [plant]: the robot's keys, over [robot]'s (merged by the checks), and
 * those that step as it swims */
static const swim_section_part plant_part = {"plant", &swim_robot_keys, NULL, 0, NULL, NULL};

static swim_status plant_change_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    return swim_robot_change_parse(obj, e->value, why, size);
}

static const swim_custom_key plant_custom[] = {
    {"change", plant_change_key, "T KEY VALUE", "s, the key's", "",
     "repeatable, in time order: from T s on the simulated robot's KEY (a [plant] key but "
     "flap_open_time, in its unit) is VALUE", 1}};
static const swim_section_part plant_change_part = {"plant", NULL,
                                                    SWIM_CUSTOM_KEYS(plant_custom), NULL, NULL};

/* ---- the parts and the sections -------------------------------------------- */

#define SC(f) offsetof(swim_scenario, f)
const swim_bound_part swim_scenario_parts[] = {
    {&swim_robot_part, SC(robot), 0},          {&swim_servo_part, SC(servo), 0},
    {&swim_gait_part, SC(gait_keys), 0},       {&swim_sim_part, SC(sim), 0},
    {&swim_initial_part, SC(initial), 0},      {&swim_map_grid_part, SC(map_grid), 0},
    {&swim_steady_part, SC(steady), 0},        {&controller_part, 0, 0},
    {&swim_link_damage_part, SC(damage), 0},   {&swim_host_part, SC(host), 0},
    {&swim_waypoints_part, SC(waypoints), 0},  {&swim_plan_part, SC(plan), 0},
    {&plant_part, SC(plant_keys), 1},          {&plant_change_part, SC(plant_changes), 0},
    {&swim_current_part, SC(sim), 0},
    {&swim_sensor_part, SC(sensor), 0},        {&swim_run_part, SC(run), 0},
    {&swim_faults_part, SC(faults), 0},        {&swim_link_part, SC(link), 0},
    {&swim_drive_part, SC(drive), 0},          {&swim_tracker_part, SC(tracker), 0},
    {&swim_tank_tracker_part, SC(tank_tracker), 0}, {&swim_tank_part, SC(tank), 0},
    {&swim_fleet_part, SC(fleet), 0},          {&swim_formation_part, SC(fleet), 0},
};
const size_t swim_scenario_n_parts = sizeof swim_scenario_parts / sizeof swim_scenario_parts[0];

const swim_scenario_section swim_scenario_sections[] = {
    {"robot", 0},    {"servo", 0},     {"gait", 0},        {"sim", 0},       {"initial", 0},
    {"map", 0},      {"controller", 1}, {"waypoints", 0},  {"plan", 0},      {"plant", 0},
    {"disturbance", 0}, {"run", 0},    {"estimator", 1},   {"faults", 0},    {"link", 0},
    {"drive", 0},    {"tracker", 0},   {"tank", 0},         {"fleet", 0},
    {"formation NAME", 0},
};
const size_t swim_scenario_n_sections =
    sizeof swim_scenario_sections / sizeof swim_scenario_sections[0];

void swim_scenario_defaults(swim_scenario *sc, const char *file)
{
    memset(sc, 0, sizeof *sc);
    snprintf(sc->path, sizeof sc->path, "%s", file);
    snprintf(sc->table_where, sizeof sc->table_where, "%s", file);
    snprintf(sc->firmware_where, sizeof sc->firmware_where, "%s", file);
    for (size_t i = 0; i < swim_scenario_n_parts; i++)
        if (swim_scenario_parts[i].part->defaults)
            swim_scenario_parts[i].part->defaults(swim_scenario_part_obj(sc, &swim_scenario_parts[i]));
    swim_ctrl_settings_default(&sc->ctrl);
    sc->kind = swim_names_find(&swim_run_kinds, "mpc");
    sc->controller = &swim_ctrl_mpc;
}
