/* The virtual tank's truth, tallied as the loop tallies a run. */
#include "swim_tank_truth.h"

#include <math.h>
#include <string.h>

#include "swim_course.h"
#include "swim_geom.h"

void swim_tank_truth_begin(swim_tank_truth *t, const swim_scenario *sc)
{
    memset(t, 0, sizeof *t);
    t->sc = sc;
    swim_point start = {sc->initial.x, sc->initial.y};
    t->done = 1; /* a [plan] has no legs to measure the truth against */
    if (sc->waypoints.n > 0 && swim_route_init(&t->route, &sc->waypoints.settings, start,
                                               sc->waypoints.point, sc->waypoints.n) == SWIM_OK) {
        t->course = (swim_course){swim_course_from_route, &t->route, swim_course_peek_route,
                                  swim_course_pass_route};
        int target;
        t->done = t->course.next(t->course.user, start.x, start.y, sc->initial.theta, &t->goal,
                                 &target);
    }
}

void swim_tank_truth_cycle(swim_tank_truth *t, const swim_plant_cycle *c)
{
    if (t->done)
        return;
    swim_loop_cycle rec = {0};
    rec.k = t->res.cycles;
    rec.weight = 1;
    rec.t = c->t;
    rec.x = c->x;
    rec.y = c->y;
    rec.heading_true = c->heading_true;
    rec.heading_ref = t->goal.heading_ref;
    rec.heading_err = swim_wrap_angle(t->goal.heading_ref - c->heading_true);
    rec.cross = swim_cross_track(&t->goal.leg, c->x, c->y);
    swim_loop_tally_cycle(&t->tally, &rec, &t->res);
    t->last_t = c->t;
    int target;
    if (t->course.next(t->course.user, c->x, c->y, c->heading_true, &t->goal, &target))
        t->done = 1;
}

void swim_tank_truth_report(swim_tank_truth *t, const swim_tank_config *c,
                            const swim_tank_result *r, swim_report *rep)
{
    const swim_scenario *sc = t->sc;
    swim_loop_tally_finish(&t->tally, &t->res);
    int n = t->res.cycles;
    swim_report_init(rep);
    swim_report_text(rep, "scenario", sc->path);
    swim_report_number(rep, "session", r->session);
    swim_report_text(rep, "ended", swim_names_name(&swim_tank_ends, r->end));
    if (r->failure[0])
        swim_report_text(rep, "error", r->failure);
    swim_report_number(rep, "speed", c->speed);
    swim_report_number(rep, "crosstrack_rms_m", n ? t->res.cross_rms : 0);
    swim_report_number(rep, "heading_error_rms_deg", n ? t->res.heading_rms * 180 / M_PI : 0);
    swim_report_number(rep, "waypoints_reached", swim_route_reached(&t->route));
    swim_report_number(rep, "waypoints_total", sc->waypoints.n);
    swim_report_number(rep, "cycles", (double)n);
    swim_report_number(rep, "time_s", n ? t->last_t - r->first_pulse_s : 0);
    swim_report_number(rep, "first_pulse_s", r->first_pulse_s);
    swim_report_number(rep, "stop_received_s", r->stop_received_s);
    swim_report_number(rep, "servo_centred_s", r->servo_centred_s);
    swim_report_number(rep, "stop_received_unix_s", r->stop_received_unix);
    swim_report_number(rep, "servo_centred_unix_s", r->servo_centred_unix);
    swim_report_number(rep, "stops_received", (double)r->stops_received);
    swim_report_number(rep, "tracker_lost_s", r->tracker_lost_s);
    swim_report_number(rep, "poses_sent", (double)r->poses_sent);
    swim_report_number(rep, "poses_dropped", (double)r->poses_dropped);
    swim_report_number(rep, "port_opens", (double)r->port_opens);
    swim_report_number(rep, "board_boots", (double)r->board_boots);
    swim_report_number(rep, "firmware_ticks", (double)r->ticks);
    swim_report_number(rep, "firmware_max_tick_cycles", (double)r->max_tick_cycles);
    swim_report_number(rep, "time_ended_s", r->time);
}
