/* summary.json of swim run, with cJSON. */
#include "swim_summary.h"

#include <math.h>
#include <stdlib.h>

#include "swim_json.h"
#include "swim_version.h"


/* The estimate and, under "sigma", its standard deviations, in the units
 * of cycles.csv. */
static void add_estimate(cJSON *o, const swim_estimate *e)
{
    static const char *const names[SWIM_EST_N] = {"current_x",       "current_y",
                                                  "turn_scale",      "turn_offset_deg",
                                                  "speed_scale",     "heading_bias_deg"};
    const double deg = 180 / M_PI, scale[SWIM_EST_N] = {1, 1, 1, deg, 1, deg};
    const double value[SWIM_EST_N] = {e->current_x,   e->current_y,   e->turn_scale,
                                      e->turn_offset, e->speed_scale, e->heading_bias};
    cJSON *est = cJSON_AddObjectToObject(o, "estimate");
    if (!est)
        return;
    for (int i = 0; i < SWIM_EST_N; i++)
        cJSON_AddNumberToObject(est, names[i], value[i] * scale[i]);
    cJSON *sig = cJSON_AddObjectToObject(est, "sigma");
    for (int i = 0; sig && i < SWIM_EST_N; i++)
        cJSON_AddNumberToObject(sig, names[i], e->sigma[i] * scale[i]);
    cJSON_AddNumberToObject(est, "updates", (double)e->updates);
}

swim_status swim_summary_write(FILE *f, const char *path, const swim_run_summary *s,
                               swim_error *err)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) {
        swim_error_set(err, path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    cJSON_AddStringToObject(o, "version", swim_version());
    cJSON_AddStringToObject(o, "scenario", s->scenario);
    cJSON_AddStringToObject(o, "controller", s->controller);
    if (s->algorithm)
        cJSON_AddStringToObject(o, "algorithm", s->algorithm);
    cJSON_AddBoolToObject(o, "completed", s->completed);
    cJSON_AddStringToObject(o, "stop_reason", s->stop_reason);
    if (s->error)
        cJSON_AddStringToObject(o, "error", s->error);
    cJSON_AddNumberToObject(o, "heading_error_rms_deg", s->heading_error_rms_deg);
    cJSON_AddNumberToObject(o, "heading_error_max_deg", s->heading_error_max_deg);
    cJSON_AddNumberToObject(o, "heading_error_rms_settled_deg", s->heading_error_rms_settled_deg);
    cJSON_AddNumberToObject(o, "crosstrack_rms_m", s->crosstrack_rms_m);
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
    cJSON_AddNumberToObject(o, "solve_us_median", s->solve_us_median);
    cJSON_AddNumberToObject(o, "solve_us_max", s->solve_us_max);
    cJSON_AddNumberToObject(o, "fallbacks", (double)s->fallbacks);
    if (s->nlopt_results) {
        cJSON_AddNumberToObject(o, "rescued", (double)s->rescued);
        cJSON *r = cJSON_AddObjectToObject(o, "nlopt_results");
        for (int k = 0; r && k < SWIM_MPC_RESULT_SLOTS; k++)
            if (s->nlopt_results[k])
                cJSON_AddNumberToObject(r, nlopt_result_to_string((nlopt_result)(k - SWIM_MPC_RESULT_BASE)),
                                        (double)s->nlopt_results[k]);
    }
    if (s->estimate)
        add_estimate(o, s->estimate);
    if (s->firmware) {
        cJSON_AddNumberToObject(o, "firmware_cycles", (double)s->firmware_cycles);
        cJSON_AddNumberToObject(o, "firmware_ticks", (double)s->firmware_ticks);
        cJSON_AddNumberToObject(o, "firmware_pulses", (double)s->firmware_pulses);
        cJSON_AddNumberToObject(o, "firmware_max_tick_cycles", (double)s->firmware_max_tick_cycles);
        cJSON_AddNumberToObject(o, "firmware_tick_budget_cycles",
                                (double)s->firmware_tick_budget_cycles);
        cJSON_AddNumberToObject(o, "frames_sent", (double)s->frames_sent);
        cJSON_AddNumberToObject(o, "frames_received", (double)s->frames_received);
        cJSON_AddNumberToObject(o, "frames_rejected", (double)s->frames_rejected);
        cJSON_AddNumberToObject(o, "board_frames_rejected", (double)s->board_frames_rejected);
        cJSON_AddNumberToObject(o, "firmware_mean_error_rms_deg",
                                s->firmware_mean_error_rms * 180 / M_PI);
        if (s->wall_s > 0)
            cJSON_AddNumberToObject(o, "realtime_factor", s->time_s / s->wall_s);
    }
    cJSON_AddNumberToObject(o, "wall_s", s->wall_s);
    cJSON_AddNumberToObject(o, "max_rss_kb", (double)s->max_rss_kb);
    return swim_json_emit(f, o, path, err);
}
