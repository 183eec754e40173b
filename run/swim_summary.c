/* summary.json of swim run, with cJSON. */
#include "swim_summary.h"

#include <math.h>
#include <stdlib.h>

#include "swim_json.h"
#include "swim_version.h"

void swim_summary_add_report(void *cjson_object, const swim_report *r)
{
    cJSON *stack[SWIM_REPORT_MAX + 1];
    int depth = 0;
    stack[0] = cjson_object;
    for (int i = 0; i < r->n; i++) {
        const swim_figure *f = &r->fig[i];
        cJSON *o = stack[depth];
        if (f->kind == SWIM_FIG_NUMBER && isfinite(f->number))
            cJSON_AddNumberToObject(o, f->name, f->number);
        else if (f->kind == SWIM_FIG_NUMBER) /* never, or not known */
            cJSON_AddNullToObject(o, f->name);
        else if (f->kind == SWIM_FIG_TEXT)
            cJSON_AddStringToObject(o, f->name, f->text);
        else if (f->kind == SWIM_FIG_BEGIN) {
            cJSON *g = cJSON_AddObjectToObject(o, f->name);
            stack[++depth] = g ? g : o;
        } else if (depth > 0) {
            depth--;
        }
    }
}

/* A summary's object, its version first (NULL and err: out of memory). */
static cJSON *summary_object(const char *path, swim_error *err)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        swim_error_set(err, path, NULL, NULL, "out of memory");
    else
        cJSON_AddStringToObject(o, "version", swim_version());
    return o;
}

swim_status swim_summary_write(FILE *f, const char *path, const swim_run_summary *s,
                               swim_error *err)
{
    cJSON *o = summary_object(path, err);
    if (!o)
        return SWIM_ERR_NOMEM;
    cJSON_AddStringToObject(o, "scenario", s->scenario);
    cJSON_AddStringToObject(o, "controller", s->controller);
    cJSON_AddStringToObject(o, "plant", s->plant);
    cJSON_AddBoolToObject(o, "completed", s->completed);
    cJSON_AddStringToObject(o, "stop_reason", s->stop_reason);
    if (s->error)
        cJSON_AddStringToObject(o, "error", s->error);
    cJSON_AddNumberToObject(o, "heading_error_rms_deg", s->heading_error_rms_deg);
    cJSON_AddNumberToObject(o, "heading_error_max_deg", s->heading_error_max_deg);
    cJSON_AddNumberToObject(o, "heading_error_rms_settled_deg", s->heading_error_rms_settled_deg);
    cJSON_AddNumberToObject(o, "crosstrack_rms_m", s->crosstrack_rms_m);
    if (isfinite(s->course_error_rms_deg)) {
        cJSON_AddNumberToObject(o, "course_error_rms_deg", s->course_error_rms_deg);
        cJSON_AddNumberToObject(o, "crab_angle_mean_deg", s->crab_angle_mean_deg);
    }
    cJSON_AddNumberToObject(o, "waypoints_reached", s->waypoints_reached);
    cJSON_AddNumberToObject(o, "waypoints_total", s->waypoints_total);
    cJSON_AddNumberToObject(o, "waypoint_miss_max_m", s->waypoint_miss_max_m);
    if (s->plan_steps_total > 0) {
        cJSON_AddNumberToObject(o, "plan_steps_done", s->plan_steps_done);
        cJSON_AddNumberToObject(o, "plan_steps_total", s->plan_steps_total);
    }
    cJSON_AddNumberToObject(o, "time_s", s->time_s);
    cJSON_AddNumberToObject(o, "cycles", s->cycles);
    cJSON_AddNumberToObject(o, "nominal_time_s", s->nominal_time_s);
    cJSON_AddNumberToObject(o, "lower_bound_time_s", s->lower_bound_time_s);
    if (s->controller_report)
        swim_summary_add_report(o, s->controller_report);
    if (s->plant_report)
        swim_summary_add_report(o, s->plant_report);
    cJSON_AddNumberToObject(o, "wall_s", s->wall_s);
    cJSON_AddNumberToObject(o, "max_rss_kb", (double)s->max_rss_kb);
    return swim_json_emit(f, o, path, err);
}

swim_status swim_summary_write_report(FILE *f, const char *path, const swim_report *r,
                                      swim_error *err)
{
    cJSON *o = summary_object(path, err);
    if (!o)
        return SWIM_ERR_NOMEM;
    swim_summary_add_report(o, r);
    return swim_json_emit(f, o, path, err);
}
