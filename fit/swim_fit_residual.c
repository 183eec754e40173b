/* The fit's residuals: each experiment swum by the full model and sampled
 * at its track's instants, and their Jacobian by central differences. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fit_problem.h"
#include "swim_geom.h"

swim_status swim_fit_problem_init(swim_fit_problem *p, const swim_robot *base, double amplitude,
                                  const swim_fit_settings *set, const swim_fit_experiment *exp,
                                  int n_exp)
{
    memset(p, 0, sizeof *p);
    p->base = base;
    p->amplitude = amplitude;
    p->set = set;
    p->exp = exp;
    p->n_exp = n_exp;
    p->limit_fraction = 1.0;
    p->offset = calloc((size_t)n_exp + 1, sizeof *p->offset);
    p->times = calloc((size_t)n_exp, sizeof *p->times);
    if (!p->offset || !p->times) {
        swim_fit_problem_free(p);
        return SWIM_ERR_NOMEM;
    }
    for (int e = 0; e < n_exp; e++) {
        const swim_track *tr = &exp[e].track;
        p->offset[e + 1] = p->offset[e] + 3 * (size_t)tr->n;
        p->times[e] = malloc(sizeof(double) * (size_t)(tr->n > 0 ? tr->n : 1));
        if (!p->times[e]) {
            swim_fit_problem_free(p);
            return SWIM_ERR_NOMEM;
        }
        for (long k = 0; k < tr->n; k++) /* a pose before the start: the robot at rest */
            p->times[e][k] = fmax(0, tr->point[k].t);
    }
    p->n_res = p->offset[n_exp];
    return SWIM_OK;
}

void swim_fit_problem_free(swim_fit_problem *p)
{
    if (p->times)
        for (int e = 0; e < p->n_exp; e++)
            free(p->times[e]);
    free(p->times);
    free(p->offset);
    p->times = NULL;
    p->offset = NULL;
}

double swim_fit_value(const swim_fit_problem *p, int j, double u)
{
    double lo = p->set->lo[j], hi = p->set->hi[j];
    return lo + (hi - lo) / (1.0 + exp(-u));
}

double swim_fit_coordinate(const swim_fit_problem *p, int j, double value)
{
    double lo = p->set->lo[j], hi = p->set->hi[j];
    return log((value - lo) / (hi - value));
}

double swim_fit_slope(const swim_fit_problem *p, int j, double u)
{
    double lo = p->set->lo[j], hi = p->set->hi[j];
    double s = 1.0 / (1.0 + exp(-u));
    return (hi - lo) * s * (1.0 - s);
}

void swim_fit_robot_at(const swim_fit_problem *p, const double *u, swim_robot *r)
{
    *r = *p->base;
    for (int j = 0; j < p->set->n_free; j++) {
        const swim_key *k = p->set->key[j];
        if (k && !swim_fit_is_extra(p->set, j))
            *(double *)((char *)r + k->offset) = swim_fit_value(p, j, u[j]) * k->to_si;
    }
}

void swim_fit_extras_at(const swim_fit_problem *p, const double *u, swim_fit_extras *x)
{
    *x = p->set->extras;
    for (int j = 0; j < p->set->n_free; j++)
        if (swim_fit_is_extra(p->set, j)) {
            const swim_key *k = p->set->key[j];
            *(double *)((char *)x + k->offset) = swim_fit_value(p, j, u[j]) * k->to_si;
        }
}

/* Experiment e's start at the point u. */
static swim_pose start_at(const swim_fit_problem *p, const double *u, int e)
{
    double v[SWIM_FIT_MAX_FREE];
    for (int j = 0; j < p->set->n_free; j++)
        v[j] = swim_fit_value(p, j, u[j]);
    return swim_fit_start_with(p->set, v, &p->exp[e].start, e);
}

double swim_fit_offset_at(const swim_fit_problem *p, const double *u, int e)
{
    double v[SWIM_FIT_MAX_FREE];
    for (int j = 0; j < p->set->n_free; j++)
        v[j] = swim_fit_offset_of(p->set, j, e) ? swim_fit_value(p, j, u[j]) : 0;
    return swim_fit_offset_with(p->set, v, e);
}

/* The gait instants of a track stamped by a clock offset from the servo's;
 * those before the start or after the end are the robot at rest or at its
 * last sample (non-decreasing, as swim_sim_sample_at needs). NULL when
 * out of memory. */
static double *offset_times(const swim_fit_experiment *x, double offset)
{
    double end = swim_fit_experiment_duration(x);
    double *t = malloc(sizeof(double) * (size_t)(x->track.n > 0 ? x->track.n : 1));
    for (long k = 0; t && k < x->track.n; k++) {
        double v = x->track.point[k].t + offset; /* before the start: at rest there */
        t[k] = v < 0 ? 0 : v > end ? end : v;
    }
    return t;
}

/* Runs an experiment for robot r and hands each track instant's sample to
 * at(), in order; stops the swim once past limit (s). times: the track's
 * instants; NULL: made here. */
typedef void (*sample_sink)(void *user, long k, const swim_sample *s);

typedef struct {
    const swim_track *track;
    const double *times;        /* the track's instants on the gait's clock */
    double limit;
    long next;
    sample_sink at;
    void *user;
} matcher;

static void match(void *user, const swim_sample *s)
{
    matcher *m = user;
    /* swim_sim_gait's last sample stands for instants at the very end */
    while (m->next < m->track->n && m->times[m->next] <= s->t + swim_track_end_slack(s->t)) {
        m->at(m->user, m->next, s);
        m->next++;
    }
}

static int past_limit(void *user, const swim_cycle *cy)
{
    const matcher *m = user;
    return cy->t_end > m->limit;
}

double *swim_fit_tracked_phi(const swim_fit_experiment *x)
{
    double *phi = malloc(sizeof(double) * (size_t)(x->track.n > 0 ? x->track.n : 1));
    for (long k = 0; phi && k < x->track.n; k++)
        phi[k] = x->track.point[k].has_phi ? x->track.point[k].phi : NAN;
    return phi;
}

/* The model's phi as the experiment says it moved: the tracker's, the
 * board's pulses through the servo model, or the gait's lobes. */
static swim_status drive_phi(swim_sim *sim, const swim_fit_experiment *x, const double *times,
                             const swim_fit_extras *ex, double limit, swim_observer *obs)
{
    if (!x->track.n_phi && !x->n_pulse)
        return swim_sim_gait(sim, &x->gait, obs);
    double end = fmin(swim_fit_experiment_duration(x), limit);
    swim_status st;
    if (x->track.n_phi) {
        double *phi = swim_fit_tracked_phi(x);
        if (!phi)
            return SWIM_ERR_NOMEM;
        if (x->n_pulse)
            st = swim_sim_follow_shaped(sim, ex->max_rate, x->max_width, x->pulse, x->n_pulse,
                                        times, phi, x->track.n, ex->phi_offset, end, obs);
        else
            st = swim_sim_follow_measured(sim, times, phi, x->track.n, ex->phi_offset, end, obs);
        free(phi);
    } else {
        st = swim_servo_model_replay(sim, ex->max_rate, x->max_width, x->pulse, x->n_pulse, end,
                                     obs);
    }
    if (st == SWIM_OK && obs->on_sample) { /* the instants at the very end */
        swim_sample s;
        swim_sim_sample_now(sim, &s);
        obs->on_sample(obs->user, &s);
    }
    return st;
}

static swim_status swim_along_track(const swim_robot *r, double amplitude,
                                    const swim_sim_settings *sim_set, const swim_fit_extras *ex,
                                    const swim_fit_experiment *x, const swim_pose *start,
                                    const double *times, double limit, sample_sink at,
                                    void *user, long *matched)
{
    swim_sim_settings set = *sim_set;
    set.current_x = isfinite(ex->current_x) ? ex->current_x : x->current_x;
    set.current_y = isfinite(ex->current_y) ? ex->current_y : x->current_y;
    set.sample_dt = 0;
    double *own = NULL;
    if (!times) {
        own = malloc(sizeof(double) * (size_t)(x->track.n > 0 ? x->track.n : 1));
        if (!own)
            return SWIM_ERR_NOMEM;
        for (long k = 0; k < x->track.n; k++)
            own[k] = fmax(0, x->track.point[k].t); /* before the start: at rest there */
        times = own;
    }
    matcher m = {&x->track, times, limit, 0, at, user};
    swim_sim sim;
    swim_status st = swim_sim_init(&sim, r, amplitude, &set, *start);
    if (st == SWIM_OK) {
        swim_sim_sample_at(&sim, times, x->track.n);
        swim_observer obs = {match, past_limit, &m, NULL};
        st = drive_phi(&sim, x, times, ex, limit, &obs);
    }
    swim_sim_free(&sim);
    free(own);
    *matched = m.next;
    return st == SWIM_ERR_STOPPED ? SWIM_OK : st;
}

typedef struct {
    const swim_fit_settings *set;
    const swim_track *track;
    double limit;
    double *res;
} weigher;

static void weigh(void *user, long k, const swim_sample *s)
{
    const weigher *w = user;
    const swim_track_point *pt = &w->track->point[k];
    double *r = w->res + 3 * k;
    int in = pt->t <= w->limit;
    r[0] = in && pt->has_x ? (s->x - pt->x) / w->set->position_sigma : 0.0;
    r[1] = in && pt->has_y ? (s->y - pt->y) / w->set->position_sigma : 0.0;
    r[2] = in && pt->has_theta ? swim_wrap_angle(s->theta - pt->theta) / w->set->heading_sigma
                               : 0.0;
}

static void fail_all(double *res, size_t n)
{
    for (size_t i = 0; i < n; i++)
        res[i] = SWIM_FIT_FAILED_RESIDUAL;
}

/* One experiment's residuals (3 per sample) for robot r, its track
 * stamped offset s from the gait's clock; nonzero when the model could not
 * swim it. */
static int experiment_residuals(const swim_fit_problem *p, const swim_robot *r,
                                const swim_fit_extras *ex, const double *u, int e, double *res)
{
    const swim_fit_experiment *x = &p->exp[e];
    size_t n = 3 * (size_t)x->track.n;
    const char *bad_key;
    char why[200];
    memset(res, 0, n * sizeof *res);
    if (swim_robot_validate(r, &bad_key, why, sizeof why) != SWIM_OK) {
        fail_all(res, n);
        return 1;
    }
    double end = swim_fit_experiment_duration(x);
    double limit = p->limit_fraction * end + swim_track_end_slack(end);
    weigher w = {p->set, &x->track, limit, res};
    double offset = swim_fit_offset_at(p, u, e);
    swim_pose start = start_at(p, u, e);
    long matched;
    double *shifted = offset != 0 ? offset_times(x, offset) : NULL;
    swim_status st = offset != 0 && !shifted
                         ? SWIM_ERR_NOMEM
                         : swim_along_track(r, p->amplitude, &p->set->sim, ex, x, &start,
                                            shifted ? shifted : p->times[e], limit, weigh, &w,
                                            &matched);
    free(shifted);
    int bad = st != SWIM_OK;
    for (size_t i = 0; i < n && !bad; i++)
        bad = !isfinite(res[i]);
    if (bad)
        fail_all(res, n);
    return bad;
}

void swim_fit_residuals(swim_fit_problem *p, const double *u, double *res, int *failed)
{
    swim_robot r;
    swim_fit_robot_at(p, u, &r);
    swim_fit_extras ex;
    swim_fit_extras_at(p, u, &ex);
    int bad = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : bad)
    for (int e = 0; e < p->n_exp; e++)
        bad += experiment_residuals(p, &r, &ex, u, e, res + p->offset[e]);
    if (bad)
        fail_all(res, p->n_res);
    p->evaluations++;
    p->simulations += p->n_exp;
    p->failed += bad;
    if (failed)
        *failed = bad != 0;
}

/* Column j of the Jacobian on experiment e's rows; a side the model cannot
 * swim makes it a one-sided difference, both sides a zero column. */
static int jacobian_block(const swim_fit_problem *p, const double *u, int e, int j, double *plus,
                          double *minus, gsl_matrix *J)
{
    size_t n = 3 * (size_t)p->exp[e].track.n;
    if (!swim_fit_acts_on(p->set, j, e)) {
        for (size_t i = 0; i < n; i++) /* another experiment's clock or start */
            gsl_matrix_set(J, p->offset[e] + i, (size_t)j, 0.0);
        return 0;
    }
    double h = p->set->fd_step;
    double up[SWIM_FIT_MAX_FREE];
    memcpy(up, u, sizeof(double) * (size_t)p->set->n_free);
    swim_robot r;
    swim_fit_extras ex;
    up[j] = u[j] + h;
    swim_fit_robot_at(p, up, &r);
    swim_fit_extras_at(p, up, &ex);
    int bad_plus = experiment_residuals(p, &r, &ex, up, e, plus);
    up[j] = u[j] - h;
    swim_fit_robot_at(p, up, &r);
    swim_fit_extras_at(p, up, &ex);
    int bad_minus = experiment_residuals(p, &r, &ex, up, e, minus);
    double *centre = NULL;
    if (bad_plus != bad_minus) {
        /* one side only: against the point itself */
        centre = bad_plus ? plus : minus;
        swim_fit_robot_at(p, u, &r);
        swim_fit_extras_at(p, u, &ex);
        experiment_residuals(p, &r, &ex, u, e, centre);
    }
    for (size_t i = 0; i < n; i++) {
        double d = 0;
        if (!bad_plus && !bad_minus)
            d = (plus[i] - minus[i]) / (2 * h);
        else if (!bad_plus)
            d = (plus[i] - centre[i]) / h;
        else if (!bad_minus)
            d = (centre[i] - minus[i]) / h;
        gsl_matrix_set(J, p->offset[e] + i, (size_t)j, d);
    }
    return bad_plus + bad_minus;
}

void swim_fit_jacobian(swim_fit_problem *p, const double *u, gsl_matrix *J)
{
    int nf = p->set->n_free, tasks = p->n_exp * nf;
    size_t most = 0;
    for (int e = 0; e < p->n_exp; e++)
        if (3 * (size_t)p->exp[e].track.n > most)
            most = 3 * (size_t)p->exp[e].track.n;
    int bad = 0, runs = 0;
#pragma omp parallel reduction(+ : bad, runs)
    {
        double *buf = malloc(sizeof(double) * 2 * (most ? most : 1));
#pragma omp for schedule(dynamic)
        for (int t = 0; t < tasks; t++) {
            int e = t / nf, j = t % nf;
            if (!buf) {
                /* no memory for this thread: a zero column, never a wrong one */
                for (size_t i = p->offset[e]; i < p->offset[e + 1]; i++)
                    gsl_matrix_set(J, i, (size_t)j, 0.0);
                bad++;
                continue;
            }
            int b = jacobian_block(p, u, e, j, buf, buf + most, J);
            bad += b;
            runs += swim_fit_acts_on(p->set, j, e) ? 2 + (b == 1) : 0;
        }
        free(buf);
    }
    p->simulations += runs;
    p->failed += bad;
}

static void keep(void *user, long k, const swim_sample *s)
{
    ((swim_sample *)user)[k] = *s;
}

swim_status swim_fit_predict(const swim_robot *robot, double amplitude,
                             const swim_sim_settings *sim_set, const swim_fit_experiment *exp,
                             double offset, swim_sample *out)
{
    swim_fit_extras ex = {5.8, 0, NAN, NAN};
    return swim_fit_predict_with(robot, amplitude, sim_set, &ex, exp, &exp->start, offset, out);
}

void swim_fit_result_extras(const swim_fit_settings *s, const swim_fit_result *r,
                            swim_fit_extras *out)
{
    *out = s->extras;
    for (int j = 0; j < s->n_free; j++)
        if (swim_fit_is_extra(s, j))
            *(double *)((char *)out + s->key[j]->offset) = r->value[j] * s->key[j]->to_si;
}

swim_status swim_fit_predict_with(const swim_robot *robot, double amplitude,
                                  const swim_sim_settings *sim_set, const swim_fit_extras *ex,
                                  const swim_fit_experiment *exp, const swim_pose *start,
                                  double offset, swim_sample *out)
{
    long matched = 0;
    double *shifted = offset != 0 ? offset_times(exp, offset) : NULL;
    if (offset != 0 && !shifted)
        return SWIM_ERR_NOMEM;
    swim_status st = swim_along_track(robot, amplitude, sim_set, ex, exp, start, shifted,
                                      INFINITY, keep, out, &matched);
    free(shifted);
    if (st == SWIM_OK && matched < exp->track.n)
        st = SWIM_ERR_INVALID; /* a track longer than its gait */
    return st;
}
