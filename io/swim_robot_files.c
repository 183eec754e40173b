/* The files made for one robot and servo (maps, tables): read whole, then
 * parsed by their own parsers, which check the robot and servo they name. */
#include <stdlib.h>

#include "swim_checked.h"
#include "swim_map_io.h"
#include "swim_table_io.h"

typedef enum { ROBOT_FILE_MAP, ROBOT_FILE_TABLE } robot_file;

static swim_status load(const char *path, robot_file what, const swim_robot *robot,
                        const swim_servo *servo, void *out, swim_error *err)
{
    char *text;
    size_t size;
    swim_status st = swim_read_file(path, &text, &size, err);
    if (st != SWIM_OK)
        return st;
    st = what == ROBOT_FILE_MAP ? swim_map_parse(path, text, size, robot, servo, out, err)
                                : swim_table_parse(path, text, size, robot, servo, out, err);
    free(text);
    return st;
}

swim_status swim_map_load(const char *path, const swim_robot *robot, const swim_servo *servo,
                          swim_map *map, swim_error *err)
{
    return load(path, ROBOT_FILE_MAP, robot, servo, map, err);
}

swim_status swim_table_load(const char *path, const swim_robot *robot, const swim_servo *servo,
                            swim_table_values *out, swim_error *err)
{
    return load(path, ROBOT_FILE_TABLE, robot, servo, out, err);
}
