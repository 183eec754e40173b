/* A fleet swum together: the robots' scenarios and sessions, the guide's
 * courses, the shared field, and the stepping in time order. */
#include "swim_fleet_state.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_controller.h"

#define FIELD_EVERY_S 5.0       /* a robot's estimate to the field this often, and a fit */
#define FIELD_GRADIENT_SIGMA 0.1 /* 1/s: the gradient's prior */

static swim_session_end refuse(char *why, size_t size, swim_session_end end, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static swim_session_end refuse(char *why, size_t size, swim_session_end end, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, size, fmt, ap);
    va_end(ap);
    return end;
}

/* ---- a robot's course ------------------------------------------------------- */

/* The truth where the robot is now, for the tallies: the last cycle's end. */
static void tally_slot(swim_fleet_run *F, swim_fleet_robot *R)
{
    swim_fleet_state st;
    swim_fleet_guide_state(F->guide, &st);
    double heading;
    swim_fleet_guide_reference(F->guide, &heading);
    swim_point slot = swim_fleet_guide_slot(F->guide, R->i, NULL);
    double ex = R->x - slot.x, ey = R->y - slot.y, e2 = ex * ex + ey * ey;
    double lateral = ex * cos(heading) + ey * sin(heading); /* right of the heading */
    R->slot_sum2 += e2;
    R->lateral_sum2 += lateral * lateral;
    R->slot_n++;
    if (!st.transition) {
        F->form_sum2 += e2;
        F->form_n++;
    }
    if (st.holding) {
        F->station_sum2 += e2;
        F->station_n++;
    }
}

static int next_locked(swim_fleet_robot *R, double x, double y, swim_goal *goal, int *target);

static int robot_next(void *user, double x, double y, double heading, swim_goal *goal,
                      int *target)
{
    (void)heading;
    swim_fleet_robot *R = user;
    pthread_mutex_lock(&R->F->lock);
    int done = next_locked(R, x, y, goal, target);
    pthread_mutex_unlock(&R->F->lock);
    return done;
}

static int next_locked(swim_fleet_robot *R, double x, double y, swim_goal *goal, int *target)
{
    swim_fleet_run *F = R->F;
    double t = swim_session_time(R->s);
    swim_fleet_guide_seen(F->guide, R->i, t, x, y);
    swim_controller *c = swim_session_controller(R->s);
    double cx = NAN, cy = NAN;
    swim_estimate e;
    if (c && F->field_ready) {
        double fx, fy, fs;
        swim_water_field_at(&F->field, x, y, &fx, &fy, &fs);
        if (isfinite(fs))
            swim_controller_share_water(c, fx, fy, fs);
    }
    if (c && swim_controller_estimate(c, &e)) {
        cx = e.current_x;
        cy = e.current_y;
    }
    int done = swim_fleet_guide_goal(F->guide, R->i, t, cx, cy, goal, target);
    if (!done)
        tally_slot(F, R);
    return done;
}

/* ---- each cycle swum ---------------------------------------------------------- */

static void field_sample(swim_fleet_run *F, swim_fleet_robot *R, const swim_loop_cycle *c)
{
    if (c->estimating && c->estimate.changes > R->changes_seen) {
        R->changes_seen = c->estimate.changes;
        R->changed_at = c->t;
        /* most of the fleet saw it within 10 s: the water changed, and
         * what the field knew is the old water */
        int saw = 0;
        double first = c->t;
        for (int j = 0; j < F->n; j++)
            if (F->r[j].changed_at >= c->t - 10) {
                saw++;
                first = fmin(first, F->r[j].changed_at);
            }
        if (2 * saw >= F->n) {
            swim_water_field_forget_before(&F->field, first);
            F->field_ready = 0;
        }
    }
    if (!c->estimating || c->t < R->next_sample || !isfinite(c->x_meas) ||
        !isfinite(c->y_meas))
        return;
    R->next_sample = c->t + FIELD_EVERY_S;
    double sigma = fmax(c->estimate.sigma[SWIM_EST_CX], c->estimate.sigma[SWIM_EST_CY]);
    swim_field_sample s = {c->t, c->x_meas, c->y_meas, c->estimate.current_x,
                           c->estimate.current_y, fmax(sigma, 1e-4)};
    if (swim_water_field_add(&F->field, &s) == SWIM_ERR_NOMEM)
        F->oom = 1;
}

/* The field fitted now and then; how far it is from the true current at
 * the robot, once the field's memory has filled. */
static void field_check(swim_fleet_run *F, const swim_loop_cycle *c)
{
    if (c->t >= F->next_fit) {
        F->next_fit = c->t + FIELD_EVERY_S;
        swim_status st = swim_water_field_fit(&F->field, c->t);
        if (st == SWIM_ERR_NOMEM)
            F->oom = 1;
        F->field_ready = F->field.fitted;
    }
    if (F->field_ready && c->t >= F->sc0->fleet.field_memory && isfinite(c->current_x) &&
        isfinite(c->current_y)) {
        double fx, fy, fs;
        swim_water_field_at(&F->field, c->x, c->y, &fx, &fy, &fs);
        F->field_sum2 += (fx - c->current_x) * (fx - c->current_x) +
                         (fy - c->current_y) * (fy - c->current_y);
        F->field_n++;
    }
}

/* A contact with any robot's last known truth: the fleet stops when the
 * scenario says so. */
static void contact_check(swim_fleet_run *F, const swim_fleet_robot *R)
{
    for (int j = 0; j < F->n; j++)
        if (j != R->i && hypot(F->r[j].x - R->x, F->r[j].y - R->y) < F->contact) {
            F->stop = 1;
            F->res->stopped_on_contact = 1;
            return;
        }
}

static int cycle_locked(swim_fleet_robot *R, const swim_loop_cycle *c);

static int robot_cycle(void *user, const swim_loop_cycle *c)
{
    swim_fleet_robot *R = user;
    pthread_mutex_lock(&R->F->lock);
    int stop = cycle_locked(R, c);
    pthread_mutex_unlock(&R->F->lock);
    return stop;
}

static int cycle_locked(swim_fleet_robot *R, const swim_loop_cycle *c)
{
    swim_fleet_run *F = R->F;
    if (R->n_path == R->cap_path) {
        long cap = R->cap_path ? 2 * R->cap_path : 256;
        swim_fleet_point *grown = realloc(R->path, sizeof *grown * (size_t)cap);
        if (!grown) {
            F->oom = 1;
            return 1;
        }
        R->path = grown;
        R->cap_path = cap;
    }
    R->path[R->n_path++] = (swim_fleet_point){c->t, c->x, c->y};
    R->x = c->x;
    R->y = c->y;
    field_sample(F, R, c);
    field_check(F, c);
    if (F->sc0->fleet.stop_on_contact)
        contact_check(F, R);
    return F->oom;
}

/* ---- the robots --------------------------------------------------------------- */

/* Robot i's scenario: the fleet's file, its overrides, then the robot's
 * start and its plant's keys. */
swim_session_end swim_fleet_robot_scenario(const char *path, const char *const *overrides,
                                           int n_overrides, const swim_scenario *fleet, int i,
                                           int with_port, swim_scenario *sc, char *why,
                                           size_t size)
{
    const swim_fleet_settings *f = &fleet->fleet;
    int n = n_overrides + 4 + f->n_plant;
    const char **ov = malloc(sizeof *ov * (size_t)n);
    char (*own)[200] = malloc(sizeof *own * (size_t)(3 + f->n_plant));
    if (!ov || !own) {
        free(ov);
        free(own);
        return refuse(why, size, SWIM_SESSION_ERROR, "out of memory");
    }
    int k = 0, m = 0;
    for (; k < n_overrides; k++)
        ov[k] = overrides[k];
    snprintf(own[m], sizeof own[m], "initial.x=%.17g", f->x[i]);
    ov[k++] = own[m++];
    snprintf(own[m], sizeof own[m], "initial.y=%.17g", f->y[i]);
    ov[k++] = own[m++];
    snprintf(own[m], sizeof own[m], "initial.heading_deg=%.17g", f->heading[i] * 180 / M_PI);
    ov[k++] = own[m++];
    char port[SWIM_FLEET_PORT_MAX + 16];
    if (with_port) {
        snprintf(port, sizeof port, "link.port=%s", f->port[i]);
        ov[k++] = port;
    }
    const char *where = NULL;
    for (int p = 0; p < f->n_plant; p++)
        if (f->plant[p].robot == i) {
            snprintf(own[m], sizeof own[m], "plant.%s=%s", f->plant[p].key, f->plant[p].value);
            ov[k++] = own[m++];
            where = f->plant[p].where;
        }
    swim_error err;
    swim_status st = swim_scenario_load(path, ov, k, sc, &err);
    free(ov);
    free(own);
    if (st != SWIM_OK) {
        if (where) { /* a [fleet] plant key the model refused: named at its line */
            const char *msg = err.msg;
            if (strncmp(msg, "-s ", 3) == 0 && strstr(msg, ": "))
                msg = strstr(msg, ": ") + 2; /* the override it was made into */
            return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [fleet] plant (robot %d): %s",
                          where, i + 1, msg);
        }
        return refuse(why, size, st == SWIM_ERR_NOMEM ? SWIM_SESSION_ERROR
                                                      : SWIM_SESSION_REFUSED,
                      "%s", err.msg);
    }
    /* one water, each robot its own tracker's and sensor's noise */
    sc->sensor.seed = (fleet->sensor.seed + 7919L * i) % 2147483647L;
    return SWIM_SESSION_OK;
}

static swim_session_end robot_scenario(swim_fleet_run *F, const char *path,
                                       const char *const *overrides, int n_overrides, int i,
                                       char *why, size_t size)
{
    swim_scenario *sc = F->r[i].sc = malloc(sizeof *sc);
    if (!sc)
        return refuse(why, size, SWIM_SESSION_ERROR, "out of memory");
    swim_session_end end = swim_fleet_robot_scenario(path, overrides, n_overrides, F->sc0, i,
                                                     F->o->live, sc, why, size);
    if (end == SWIM_SESSION_OK && F->o->live) /* its poses: the fleet's one tracker's */
        sc->tracker = F->feeds[i];
    return end;
}

/* A robot's voice: the fleet's, without the robot's own line at its end
 * (the fleet has one for all). */
static void robot_say(void *user, swim_say_kind kind, const char *text)
{
    const swim_voice *v = user;
    if (kind != SWIM_SAY_DONE && v->say)
        v->say(v->user, kind, text);
}

static swim_session_end open_robots(swim_fleet_run *F, const char *path,
                                    const char *const *overrides, int n_overrides,
                                    char *why, size_t size)
{
    swim_session_parts parts;
    for (int i = 0; i < F->n; i++) {
        swim_fleet_robot *R = &F->r[i];
        R->F = F;
        R->i = i;
        R->x = F->sc0->fleet.x[i];
        R->y = F->sc0->fleet.y[i];
        R->changed_at = -INFINITY;
        swim_session_end end = robot_scenario(F, path, overrides, n_overrides, i, why, size);
        if (end != SWIM_SESSION_OK)
            return end;
        if (F->o->dir)
            snprintf(R->dir, sizeof R->dir, "%s/robot%d", F->o->dir, i + 1);
        R->course = (swim_course){robot_next, R, NULL, NULL};
        swim_session_options so = {.cmd = F->o->live ? "drive" : "fleet",
                                   .plant = F->o->live ? "robot" : NULL,
                                   .dir = F->o->dir ? R->dir : NULL,
                                   .map_path = F->o->map_path, .given = i ? &parts : NULL,
                                   .dry_run = F->o->dry_run, .quiet = F->o->live,
                                   .interrupted = &F->halt, .voice = F->o->voice,
                                   .course = &R->course, .on_cycle = robot_cycle, .user = R};
        so.voice.say = i ? NULL : robot_say; /* one robot's warnings are every robot's */
        so.voice.user = (void *)&F->o->voice;
        end = swim_session_open(R->sc, &so, &R->s);
        if (end != SWIM_SESSION_OK && F->n > 1)
            return refuse(why, size, end, "robot %d: %s", i + 1, swim_session_why(R->s));
        if (end != SWIM_SESSION_OK)
            return refuse(why, size, end, "%s", swim_session_why(R->s));
        if (i == 0)
            swim_session_parts_of(R->s, &parts);
    }
    return SWIM_SESSION_OK;
}

/* ---- live: the one tracker, a dry run --------------------------------------------- */

swim_session_end swim_fleet_live_robots(const swim_scenario *sc, const char *path,
                                        char (*ids)[SWIM_TRACKER_ID_MAX], char *why,
                                        size_t size)
{
    int n = sc->fleet.n, got = swim_tracker_ids_of(&sc->tracker, n, ids, n);
    if (got != n)
        return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [tracker] ids: %d ids for %d robots "
                      "(one a robot, in the order of [fleet] robot)", path, got, n);
    for (int i = 0; i < n; i++)
        if (!sc->fleet.port[i][0])
            return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [fleet] port: robot %d has no "
                          "serial port (port = %d PATH)", path, i + 1, i + 1);
    return SWIM_SESSION_OK;
}

/* Each robot's tracker id ([tracker] ids, or 1, 2, ...), then the tracker's
 * socket and a pipe a robot. */
static swim_session_end open_tracker(swim_fleet_run *F, const char *path, char *why,
                                     size_t size)
{
    const swim_tracker_settings *t = &F->sc0->tracker;
    char(*ids)[SWIM_DEMUX_ID_MAX] = calloc((size_t)F->n, sizeof *ids);
    F->feeds = calloc((size_t)F->n, sizeof *F->feeds);
    if (!ids || !F->feeds) {
        free(ids);
        return refuse(why, size, SWIM_SESSION_ERROR, "out of memory");
    }
    swim_session_end end = swim_fleet_live_robots(F->sc0, path, ids, why, size);
    if (end != SWIM_SESSION_OK) {
        free(ids);
        return end;
    }
    char w[600];
    swim_status st = swim_tracker_demux_open(t, (const char(*)[SWIM_DEMUX_ID_MAX])ids, F->n,
                                             F->feeds, &F->demux, w, sizeof w);
    free(ids);
    if (st != SWIM_OK)
        return refuse(why, size, st == SWIM_ERR_INVALID ? SWIM_SESSION_REFUSED
                                                         : SWIM_SESSION_ERROR, "%s: %s", path, w);
    return SWIM_SESSION_OK;
}

/* --dry-run: every robot connected, what was found, the tracker's lines
 * by robot over two seconds; nothing moved. */
static void say_found(swim_fleet_run *F)
{
    const swim_voice *v = &F->o->voice;
    for (int i = 0; i < F->n; i++) {
        const swim_live_found *f = swim_session_found(F->r[i].s);
        if (!f)
            continue;
        swim_voice_say(v, SWIM_SAY_NOTE, "robot %d on %s: its board speaks link v%u, stops %u ms "
                       "after the host falls silent; the tracker has it at (%.3f, %.3f) m, "
                       "heading %.1f deg", i + 1, F->sc0->fleet.port[i], f->hello.version,
                       f->hello.link_timeout_ms, f->start.x, f->start.y,
                       f->start.theta * 180 / M_PI);
    }
    struct timespec two = {2, 0};
    nanosleep(&two, NULL);
    swim_demux_stats s;
    swim_tracker_demux_stats(F->demux, &s);
    char per[800] = "";
    for (int i = 0; i < F->n && strlen(per) < sizeof per - 40; i++)
        snprintf(per + strlen(per), sizeof per - strlen(per), "%s%ld", i ? ", " : "",
                 s.per_robot[i]);
    swim_voice_say(v, SWIM_SAY_NOTE, "the tracker: %ld lines, by robot %s; %ld of no robot's id%s%s%s",
                   s.lines, per, s.unknown, s.unknown ? " (the first: '" : "",
                   s.first_unknown, s.unknown ? "')" : "");
    swim_voice_say(v, SWIM_SAY_NOTE, "dry run: nothing was moved");
}

/* ---- the stepping ------------------------------------------------------------ */

/* A binary heap of the active robots by the time their next cycle starts. */
typedef struct {
    int *at;
    int n;
    const swim_fleet_run *F;
} robot_heap;

static double time_of(const robot_heap *h, int k)
{
    return swim_session_time(h->F->r[h->at[k]].s);
}

static void sift_down(robot_heap *h, int k)
{
    for (;;) {
        int l = 2 * k + 1, r = l + 1, m = k;
        if (l < h->n && time_of(h, l) < time_of(h, m))
            m = l;
        if (r < h->n && time_of(h, r) < time_of(h, m))
            m = r;
        if (m == k)
            return;
        int tmp = h->at[k];
        h->at[k] = h->at[m];
        h->at[m] = tmp;
        k = m;
    }
}

static void swim_all(swim_fleet_run *F)
{
    int at[SWIM_FLEET_MAX];
    robot_heap h = {at, 0, F};
    for (int i = 0; i < F->n; i++)
        if (F->r[i].active)
            at[h.n++] = i;
    for (int k = h.n / 2 - 1; k >= 0; k--)
        sift_down(&h, k);
    while (h.n > 0) {
        if (F->stop || F->oom || (F->o->interrupted && *F->o->interrupted))
            break;
        swim_fleet_robot *R = &F->r[at[0]];
        if (swim_session_step(R->s)) {
            sift_down(&h, 0);
        } else {
            R->active = 0;
            at[0] = at[--h.n];
            sift_down(&h, 0);
        }
    }
    for (int i = 0; i < F->n; i++) /* the fleet stops as one */
        if (F->r[i].active)
            swim_session_halt(F->r[i].s, SWIM_STOP_FLEET);
}

/* ---- live: a thread a robot ------------------------------------------------------ */

static void *robot_thread(void *arg)
{
    swim_fleet_robot *R = arg;
    swim_fleet_run *F = R->F;
    swim_session_end end = swim_session_swim(R->s);
    pthread_mutex_lock(&F->lock);
    R->end = end;
    R->finished = 1;
    if (!swim_session_result_of(R->s)->loop.completed)
        F->halt = 1; /* a robot that stopped for any reason stops them all */
    F->n_done++;
    pthread_cond_signal(&F->done);
    pthread_mutex_unlock(&F->lock);
    return NULL;
}

/* Every robot swum at once; the user's stop, or any robot's, stops all. */
static void swim_live(swim_fleet_run *F)
{
    pthread_cond_init(&F->done, NULL);
    F->n_done = 0;
    int started = 0;
    for (int i = 0; i < F->n; i++) {
        F->r[i].begun = 1;
        if (pthread_create(&F->r[i].thread, NULL, robot_thread, &F->r[i]) != 0) {
            F->r[i].begun = 0;
            F->halt = 1;
            break;
        }
        started++;
    }
    pthread_mutex_lock(&F->lock);
    while (F->n_done < started) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 50000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&F->done, &F->lock, &ts);
        if (F->o->interrupted && *F->o->interrupted)
            F->halt = 1;
    }
    pthread_mutex_unlock(&F->lock);
    for (int i = 0; i < started; i++)
        pthread_join(F->r[i].thread, NULL);
    pthread_cond_destroy(&F->done);
}

/* ---- the whole --------------------------------------------------------------- */

static void free_run(swim_fleet_run *F)
{
    for (int i = 0; F->r && i < F->n; i++) {
        swim_session_free(F->r[i].s);
        free(F->r[i].sc);
        free(F->r[i].path);
    }
    free(F->r);
    swim_fleet_guide_free(F->guide);
    swim_water_field_free(&F->field);
    free(F->sep_t);
    free(F->sep_d);
    free(F->grid);
    free(F->sc0);
    swim_tracker_demux_close(F->demux);
    free(F->feeds);
    pthread_mutex_destroy(&F->lock);
}

/* The fleet's own checks, the separation resolved. */
static swim_session_end check_fleet(swim_fleet_run *F, const char *path, char *why,
                                    size_t size)
{
    swim_scenario *sc = F->sc0;
    if (sc->fleet.n < 1)
        return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [fleet] has no robot (robot = X Y "
                      "THETA_DEG, one line a robot)", path);
    if (!sc->controller) /* boards in the loop: each its Uno program in simavr */
        swim_voice_say(&F->o->voice, SWIM_SAY_WARNING, "[controller] kind = firmware: each "
                       "robot's board steers the heading the fleet gives it at its table's "
                       "speed, with no estimate of the current: it cannot slow down to hold its "
                       "slot, so the formation is loose (kind = mpc, or swim drive in gait "
                       "mode, is how a fleet keeps it)");
    F->sep = sc->fleet.separation > 0 ? sc->fleet.separation : 3 * sc->robot.radius;
    F->contact = 2 * sc->robot.radius;
    swim_fleet_place at;
    char w[400];
    if (swim_fleet_check(&sc->fleet, &sc->waypoints, F->sep, &at, w, sizeof w) != SWIM_OK) {
        char where[SWIM_ORIGIN_MAX];
        if (at.line < 0) /* a plant key's: its own file:line */
            snprintf(where, sizeof where, "%s", sc->fleet.plant[-1 - at.line].where);
        else
            swim_ini_place(path, at.line, where, sizeof where);
        return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [%s] %s: %s", where, at.section,
                      at.key, w);
    }
    if (F->sep < F->contact)
        return refuse(why, size, SWIM_SESSION_REFUSED, "%s: [fleet] separation: %.3g m is under "
                      "two [robot] radius (%.3g m): the robots would touch", path, F->sep,
                      F->contact);
    return SWIM_SESSION_OK;
}

static swim_fleet_speeds speeds_of(const swim_session *s)
{
    swim_session_parts p;
    swim_session_parts_of(s, &p);
    double slow = swim_map_straight_speed(p.map, p.map->grid.omega_min);
    return (swim_fleet_speeds){p.turns->top_speed, fmax(0, slow)};
}

/* Every robot's end: its outputs, its figures. */
static swim_session_end finish_robots(swim_fleet_run *F, char *why, size_t size)
{
    swim_session_end worst = SWIM_SESSION_OK;
    swim_fleet_result *res = F->res;
    res->completed = 1;
    for (int i = 0; i < F->n; i++) {
        swim_fleet_robot *R = &F->r[i];
        if (!R->begun)
            continue;
        swim_session_end end = R->finished ? R->end : swim_session_finish_swim(R->s);
        const swim_session_result *r = swim_session_result_of(R->s);
        res->completed &= r->loop.completed;
        res->time_s = fmax(res->time_s, r->loop.time);
        snprintf(res->stop[i], sizeof res->stop[i], "%s", swim_stop_reason_name(r->loop.stop));
        res->slot_rms_m[i] = R->slot_n ? sqrt(R->slot_sum2 / R->slot_n) : NAN;
        res->crosstrack_rms_m[i] = R->slot_n ? sqrt(R->lateral_sum2 / R->slot_n) : NAN;
        if (end == SWIM_SESSION_ERROR || end == SWIM_SESSION_REFUSED ||
            (end == SWIM_SESSION_FAILED && worst != SWIM_SESSION_ERROR)) {
            worst = end;
            snprintf(why, size, "robot %d: %s", i + 1, swim_session_why(R->s));
        }
    }
    swim_fleet_state st;
    swim_fleet_guide_state(F->guide, &st);
    res->completed &= st.done;
    res->changes = st.changes;
    return worst;
}

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

swim_session_end swim_fleet_swim(const char *path, const char *const *overrides,
                                 int n_overrides, const swim_fleet_options *o,
                                 swim_fleet_result *out, char *why, size_t why_size)
{
    double wall0 = wall_clock();
    swim_fleet_run F = {.o = o, .res = out};
    pthread_mutex_init(&F.lock, NULL);
    memset(out, 0, sizeof *out);
    why[0] = '\0';
    swim_error err;
    swim_session_end end = SWIM_SESSION_OK;
    if (!(F.sc0 = malloc(sizeof *F.sc0)))
        return refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory");
    swim_status st = swim_scenario_load(path, overrides, n_overrides, F.sc0, &err);
    if (st != SWIM_OK) {
        free(F.sc0);
        return refuse(why, why_size, st == SWIM_ERR_NOMEM ? SWIM_SESSION_ERROR
                                                          : SWIM_SESSION_REFUSED, "%s", err.msg);
    }
    end = check_fleet(&F, path, why, why_size);
    F.n = out->n = F.sc0->fleet.n;
    out->separation_m = F.sep;
    if (end == SWIM_SESSION_OK && !(F.r = calloc((size_t)F.n, sizeof *F.r)))
        end = refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory");
    if (end == SWIM_SESSION_OK && o->live)
        end = open_tracker(&F, path, why, why_size);
    if (end == SWIM_SESSION_OK)
        end = open_robots(&F, path, overrides, n_overrides, why, why_size);
    if (end == SWIM_SESSION_OK) {
        const swim_fleet_settings *f = &F.sc0->fleet;
        swim_fleet_speeds sp = speeds_of(F.r[0].s);
        double speed = f->speed > 0 ? f->speed : 0.5 * sp.top;
        F.guide = swim_fleet_guide_new(f, &F.sc0->waypoints, F.sep, speed, sp);
        swim_fleet_point c = {0, 0, 0};
        for (int i = 0; i < F.n; i++) {
            c.x += f->x[i] / F.n;
            c.y += f->y[i] / F.n;
        }
        swim_water_field_init(&F.field, c.x, c.y, f->field_memory, FIELD_GRADIENT_SIGMA);
        if (!F.guide)
            end = refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory");
    }
    if (end == SWIM_SESSION_OK && o->dry_run) {
        say_found(&F);
        free_run(&F);
        return SWIM_SESSION_OK;
    }
    for (int i = 0; !o->live && end == SWIM_SESSION_OK && i < F.n; i++) {
        end = swim_session_begin(F.r[i].s);
        F.r[i].begun = F.r[i].active = end == SWIM_SESSION_OK;
        if (end != SWIM_SESSION_OK)
            snprintf(why, why_size, "%s", swim_session_why(F.r[i].s));
    }
    if (end == SWIM_SESSION_OK) {
        if (o->live)
            swim_live(&F);
        else
            swim_all(&F);
        end = finish_robots(&F, why, why_size);
        if (F.oom)
            end = refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory recording the fleet");
    }
    if (end == SWIM_SESSION_OK || end == SWIM_SESSION_FAILED) {
        if (swim_fleet_tally_separation(&F) != SWIM_OK)
            end = refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory");
        out->formation_error_rms_m = F.form_n ? sqrt(F.form_sum2 / F.form_n) : NAN;
        out->station_error_rms_m = F.station_n ? sqrt(F.station_sum2 / F.station_n) : NAN;
        out->field_rms_robots_m_s = F.field_n ? sqrt(F.field_sum2 / F.field_n) : NAN;
        if (swim_fleet_make_grid(&F) != SWIM_OK)
            end = refuse(why, why_size, SWIM_SESSION_ERROR, "out of memory");
    }
    out->wall_s = wall_clock() - wall0; /* the outputs' writing aside */
    if ((end == SWIM_SESSION_OK || end == SWIM_SESSION_FAILED) && o->dir &&
        swim_fleet_write(&F, o->dir, &err) != SWIM_OK)
        end = refuse(why, why_size, SWIM_SESSION_ERROR, "%s", err.msg);
    if (end == SWIM_SESSION_OK && !out->completed)
        end = SWIM_SESSION_INCOMPLETE;
    free_run(&F);
    return end;
}
