/* The current, plant and sensor estimator (an EKF); the belief that feeds
 * it is swim_belief.c. */
#include "swim_estimator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_est_noise.h"
#include "swim_geom.h"

#define DEG (M_PI / 180)
/* cycles after a detected change in which only the water is learnt */
#define CHANGE_CYCLES 12

void swim_estimator_settings_default(swim_estimator_settings *s)
{
    s->enabled = 1;
    s->heading_sigma = 1.0 * DEG;
    s->position_sigma = 0.005;
    s->transient_sigma = 0.004;
    s->current_sigma = 0.03;
    s->gradient_sigma = 0;
    s->turn_scale_sigma = 0.3;
    s->turn_offset_sigma = 2.0 * DEG;
    s->speed_scale_sigma = 0.3;
    s->heading_bias_sigma = 5.0 * DEG;
    s->memory_cycles = 1000;
    s->current_memory_cycles = 0;
    s->change_detect = 1;
    s->change_threshold = 8;
    s->tune_noise = 1;
    s->truth = 0;
    s->told_changes = 0;
}

#define EST(f) offsetof(swim_estimator_settings, f)
static const swim_key estimator_keys[] = {
    SWIM_KEY_B("enabled", EST(enabled), "estimate the current, the plant and the sensor"),
    SWIM_KEY_R("heading_sigma_deg", EST(heading_sigma), DEG, 0.01, 30, 0,
               "deg", "noise of a measured cycle-mean heading"),
    SWIM_KEY_R("position_sigma", EST(position_sigma), 1.0, 1e-5, 1, 0,
               "m", "error of a predicted displacement"),
    SWIM_KEY_R("transient_sigma", EST(transient_sigma), 1.0, 0, 1, 0,
               "m s/rad", "displacement error per rad/s of gait change, m"),
    SWIM_KEY_R("current_sigma", EST(current_sigma), 1.0, 1e-5, 5, 0,
               "m/s", "prior uncertainty of the current"),
    SWIM_KEY_R("gradient_sigma", EST(gradient_sigma), 1.0, 0, 1, 0, "1/s",
               "prior uncertainty of the current's gradient in space (0: the water is taken "
               "as uniform; 0.01 for a shear or a swirl)"),
    SWIM_KEY_R("turn_scale_sigma", EST(turn_scale_sigma), 1.0, 1e-5, 5, 0,
               "1", "prior uncertainty of the turn scale"),
    SWIM_KEY_R("turn_offset_sigma_deg", EST(turn_offset_sigma), DEG, 1e-5, 90, 0,
               "deg", "prior uncertainty of the turn offset, deg per cycle"),
    SWIM_KEY_R("speed_scale_sigma", EST(speed_scale_sigma), 1.0, 1e-5, 5, 0,
               "1", "prior uncertainty of the speed scale"),
    SWIM_KEY_R("heading_bias_sigma_deg", EST(heading_bias_sigma), DEG, 1e-5, 90, 0,
               "deg", "prior uncertainty of the heading bias"),
    SWIM_KEY_R("memory_cycles", EST(memory_cycles), 1.0, 1, 1e6, 0,
               "cycles", "cycles over which the estimate forgets"),
    SWIM_KEY_R("current_memory_cycles", EST(current_memory_cycles), 1.0, 0, 1e6, 0, "cycles",
               "cycles over which the current's estimate forgets (0: memory_cycles; about 30 "
               "for water that gusts or turns in time, which also quiets the change detector)"),
    SWIM_KEY_B("change_detect", EST(change_detect),
               "detect a change of the current and learn the new one at once"),
    SWIM_KEY_R("change_threshold", EST(change_threshold), 1.0, 1, 1e4, 0,
               "1", "the change detector's threshold (a chi-square of 2 degrees of freedom: "
               "the last cycles' position innovations summed)"),
    SWIM_KEY_B("tune_noise", EST(tune_noise),
               "take a measured noise over twice what position_sigma or heading_sigma_deg say "
               "(the innovations' autocovariance)"),
    SWIM_KEY_B("truth", EST(truth),
               "simulation only, the oracle: the estimate is the plant's truth each cycle and "
               "the map is identified for the plant's robot"),
    SWIM_KEY_B("told_changes", EST(told_changes),
               "simulation only: the estimator is told the cycle the plant's current steps "
               "in and opens its uncertainty there (a change detector's best; bench/oracle.sh)"),
};
const swim_key_table swim_estimator_keys = SWIM_KEY_TABLE(estimator_keys);

swim_status swim_estimator_settings_validate(const swim_estimator_settings *s,
                                             const char **bad_key, char *why, size_t size)
{
    return swim_keys_validate(&swim_estimator_keys, s, bad_key, why, size);
}

SWIM_SECTION_VALIDATE(estimator, swim_estimator_settings_validate)
const swim_section_part swim_estimator_part = {"estimator", &swim_estimator_keys, NULL, 0, NULL,
                                               estimator_ok};

void swim_estimate_neutral(swim_estimate *e)
{
    memset(e, 0, sizeof *e);
    e->turn_scale = 1;
    e->speed_scale = 1;
    e->displacement_sigma = e->heading_noise = e->rest_noise = NAN;
}

static double prior_sigma(const swim_estimator_settings *s, int i)
{
    const double sig[SWIM_EST_N] = {s->current_sigma,     s->current_sigma,
                                    s->turn_scale_sigma,  s->turn_offset_sigma,
                                    s->speed_scale_sigma, s->heading_bias_sigma,
                                    s->gradient_sigma,    s->gradient_sigma,
                                    s->gradient_sigma,    s->gradient_sigma,
                                    0, 0, 0, 0}; /* the poses' errors: set as they come */
    return sig[i];
}

void swim_estimator_init(swim_estimator *e, const swim_estimator_settings *s)
{
    memset(e, 0, sizeof *e);
    e->set = *s;
    e->x[SWIM_EST_TURN_SCALE] = 1;
    e->x[SWIM_EST_SPEED_SCALE] = 1;
    for (int i = 0; i < SWIM_EST_N; i++) {
        double sg = prior_sigma(s, i);
        e->P[i][i] = sg * sg;
    }
}

/* The random walks: each variance grows by its prior over memory_cycles,
 * so old cycles are forgotten. */
static void random_walk(swim_estimator *e)
{
    for (int i = 0; i < SWIM_EST_N; i++) {
        double sg = prior_sigma(&e->set, i), mem = e->set.memory_cycles;
        if ((i == SWIM_EST_CX || i == SWIM_EST_CY) && e->set.current_memory_cycles > 0)
            mem = e->set.current_memory_cycles;
        e->P[i][i] += sg * sg / mem;
    }
}

/* Where an estimate may go: beyond these the map says nothing useful. */
static void clamp_state(double *x)
{
    const double lo[SWIM_EST_N] = {-1, -1, 0.2, -0.5, 0.2, -0.8, -1, -1, -1, -1, -1, -1, -1, -1};
    const double hi[SWIM_EST_N] = {1, 1, 5, 0.5, 5, 0.8, 1, 1, 1, 1, 1, 1, 1, 1};
    for (int i = 0; i < SWIM_EST_N; i++)
        x[i] = fmin(hi[i], fmax(lo[i], x[i]));
}

void swim_estimator_get(const swim_estimator *e, swim_estimate *out)
{
    out->current_x = e->x[SWIM_EST_CX];
    out->current_y = e->x[SWIM_EST_CY];
    out->turn_scale = e->x[SWIM_EST_TURN_SCALE];
    out->turn_offset = e->x[SWIM_EST_TURN_OFFSET];
    out->speed_scale = e->x[SWIM_EST_SPEED_SCALE];
    out->heading_bias = e->x[SWIM_EST_HEADING_BIAS];
    for (int i = 0; i < 4; i++)
        out->gradient[i] = e->x[SWIM_EST_GXX + i];
    for (int i = 0; i < SWIM_EST_N; i++)
        out->sigma[i] = sqrt(fmax(0, e->P[i][i]));
    out->updates = e->updates;
    out->changes = e->changes;
    out->shared = e->shared;
    out->displacement_sigma = swim_estimator_displacement_sigma(e);
    out->heading_noise = swim_estimator_heading_noise(e);
    out->rest_noise = e->rest_noise > 0 ? e->rest_noise : NAN;
}

/* with the tracker's noise carried by the state, the white part of a
 * displacement's (the map's own error) at least this share of
 * position_sigma */
#define WHITE_FLOOR 0.5

/* Inverts the symmetric positive 3 x 3 matrix S; 0 when singular. */
static int invert3(const double S[3][3], double inv[3][3])
{
    double a = S[0][0], b = S[0][1], c = S[0][2], d = S[1][1], f = S[1][2], g = S[2][2];
    double A = d * g - f * f, B = c * f - b * g, C = b * f - c * d;
    double det = a * A + b * B + c * C;
    if (!(fabs(det) > 1e-300) || !isfinite(det))
        return 0;
    inv[0][0] = A / det;
    inv[0][1] = inv[1][0] = B / det;
    inv[0][2] = inv[2][0] = C / det;
    inv[1][1] = (a * g - c * c) / det;
    inv[1][2] = inv[2][1] = (b * c - a * f) / det;
    inv[2][2] = (a * d - b * b) / det;
    return 1;
}

/* The measurement model h(x), its Jacobian H, and turn: the derivative of
 * the predicted displacement with respect to the measured heading. */
static void model(const double *x, const swim_est_prediction *p, const swim_est_measurement *m,
                  double h[3], double H[3][SWIM_EST_N], double turn[2])
{
    double hd = m->heading - x[SWIM_EST_HEADING_BIAS], ks = x[SWIM_EST_SPEED_SCALE];
    double dx, dy, ddx, ddy;
    swim_from_heading_frame(hd, p->forward, p->lateral, &dx, &dy);
    /* d/d(heading) of the rotated displacement; the bias enters with a minus */
    swim_from_heading_frame(hd + M_PI / 2, p->forward, p->lateral, &ddx, &ddy);
    memset(H, 0, sizeof(double) * 3 * SWIM_EST_N);
    h[0] = x[SWIM_EST_TURN_SCALE] * p->increment + x[SWIM_EST_TURN_OFFSET];
    H[0][SWIM_EST_TURN_SCALE] = p->increment;
    H[0][SWIM_EST_TURN_OFFSET] = 1;
    /* the current over the cycle: at its start, plus the gradient over
     * half the way swum (the mean along a straight path) */
    double hx = 0.5 * m->dx, hy = 0.5 * m->dy, T = p->period;
    h[1] = ks * dx + T * (x[SWIM_EST_CX] + x[SWIM_EST_GXX] * hx + x[SWIM_EST_GXY] * hy);
    h[2] = ks * dy + T * (x[SWIM_EST_CY] + x[SWIM_EST_GYX] * hx + x[SWIM_EST_GYY] * hy);
    H[1][SWIM_EST_CX] = H[2][SWIM_EST_CY] = T;
    H[1][SWIM_EST_GXX] = H[2][SWIM_EST_GYX] = T * hx;
    H[1][SWIM_EST_GXY] = H[2][SWIM_EST_GYY] = T * hy;
    H[1][SWIM_EST_SPEED_SCALE] = dx;
    H[2][SWIM_EST_SPEED_SCALE] = dy;
    H[1][SWIM_EST_HEADING_BIAS] = -ks * ddx;
    H[2][SWIM_EST_HEADING_BIAS] = -ks * ddy;
    turn[0] = ks * ddx;
    turn[1] = ks * ddy;
}

void swim_estimator_predict_displacement(const swim_estimator *e, const swim_est_prediction *p,
                                         double heading, double *dx, double *dy)
{
    swim_est_measurement m = {0, heading, 0, 0, 1};
    double h[3], H[3][SWIM_EST_N], turn[2];
    model(e->x, p, &m, h, H, turn);
    *dx = h[1];
    *dy = h[2];
}

/* PHt = P H^T. */
static void p_ht(const double P[SWIM_EST_N][SWIM_EST_N], const double H[3][SWIM_EST_N],
                 double PHt[SWIM_EST_N][3])
{
    for (int i = 0; i < SWIM_EST_N; i++)
        for (int j = 0; j < 3; j++) {
            double v = 0;
            for (int k = 0; k < SWIM_EST_N; k++)
                v += P[i][k] * H[j][k];
            PHt[i][j] = v;
        }
}

/* S = R + H P H^T, with PHt = P H^T. */
static void innovation_cov(const double R[3][3], const double H[3][SWIM_EST_N],
                           const double PHt[SWIM_EST_N][3], double S[3][3])
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
            double v = R[a][b];
            for (int k = 0; k < SWIM_EST_N; k++)
                v += H[a][k] * PHt[k][b];
            S[a][b] = v;
        }
}

/* Whether each cycle of the window's first n pushed the way their sum
 * does by more than its own standard deviation: a step of the current
 * adds to every innovation the same way, while a stray pose enters one
 * displacement and leaves the next (r_k = n_k - n_(k-1)), so that a
 * window with it holds one cycle that does and one that does not. */
static int every_cycle_agrees(const swim_estimator *e, int n, const double sum[2])
{
    double len = hypot(sum[0], sum[1]);
    if (!(len > 0))
        return 0;
    double u[2] = {sum[0] / len, sum[1] / len};
    for (int i = 0; i < n; i++) {
        const struct swim_est_past *w = &e->window[i];
        if (!w->m.has_position)
            continue;
        double along = w->r[0] * u[0] + w->r[1] * u[1];
        double var = w->S[0] * u[0] * u[0] + 2 * w->S[1] * u[0] * u[1] + w->S[2] * u[1] * u[1];
        if (!(along > sqrt(var)))
            return 0;
    }
    return 1;
}

/* A step of the current in the mean of the position innovations (a
 * generalised likelihood ratio): the sum of the last n of them (2 to the
 * window) against the sum of their covariances, a chi-square of 2 degrees
 * of freedom without a change, and each of them the sum's way. Returns the
 * n most likely to hold the change when its statistic passes the
 * threshold, else 0. */
static int change_onset(const swim_estimator *e)
{
    double sum[5] = {0}, best = e->set.change_threshold;
    int onset = 0, seen = 0;
    for (int n = 0; n < e->window_n; n++) {
        const struct swim_est_past *w = &e->window[n];
        if (!w->m.has_position)
            continue;
        const double v[5] = {w->r[0], w->r[1], w->S[0], w->S[1], w->S[2]};
        for (int a = 0; a < 5; a++)
            sum[a] += v[a];
        double det = sum[2] * sum[4] - sum[3] * sum[3];
        if (++seen < 2 || !(det > 0))
            continue;
        double g = (sum[4] * sum[0] * sum[0] - 2 * sum[3] * sum[0] * sum[1] +
                    sum[2] * sum[1] * sum[1]) / det;
        if (g > best && every_cycle_agrees(e, n + 1, sum)) {
            best = g;
            onset = n + 1;
        }
    }
    return onset;
}

/* The measurement noise. The heading's noise enters twice: in the
 * increment (this cycle's and the last one's) and in the rotation of the
 * predicted displacement (this cycle's), which correlates them. A lost
 * pose: the position rows say nothing (their residuals r zeroed). */
static void measurement_noise(const swim_estimator *e, const swim_est_prediction *p,
                              const swim_est_measurement *m, const double turn[2], double r[3],
                              double R[3][3])
{
    const swim_estimator_settings *s = &e->set;
    /* a known tracker's noise is carried by the state, as the poses'; what
     * position_sigma says beyond it (at least a share: the map's own
     * error) stays white */
    double pn = swim_est_pose_noise(e), ps = s->position_sigma, hs = swim_est_heading_sigma(e);
    if (pn > 0)
        ps = sqrt(fmax(ps * ps - 2 * pn * pn, WHITE_FLOOR * WHITE_FLOOR * ps * ps));
    double sp = ps + s->transient_sigma * p->gait_change;
    double sh2 = hs * hs;
    double noise[3][3] = {
        {2 * sh2, -sh2 * turn[0], -sh2 * turn[1]},
        {-sh2 * turn[0], sp * sp + sh2 * turn[0] * turn[0], sh2 * turn[0] * turn[1]},
        {-sh2 * turn[1], sh2 * turn[0] * turn[1], sp * sp + sh2 * turn[1] * turn[1]}};
    memcpy(R, noise, sizeof noise);
    if (!m->has_position) {
        r[1] = r[2] = 0;
        R[0][1] = R[0][2] = R[1][0] = R[2][0] = R[1][2] = R[2][1] = 0;
        R[1][1] = R[2][2] = 1e12;
    }
}

/* The current's uncertainty set to variance per axis, with no
 * correlation with the rest (what was known of it is gone). */
static void reset_current(swim_estimator *e, double variance)
{
    for (int i = 0; i < SWIM_EST_N; i++)
        e->P[SWIM_EST_CX][i] = e->P[i][SWIM_EST_CX] = e->P[SWIM_EST_CY][i] =
            e->P[i][SWIM_EST_CY] = 0;
    e->P[SWIM_EST_CX][SWIM_EST_CX] = e->P[SWIM_EST_CY][SWIM_EST_CY] = variance;
}

/* A change of the current: its uncertainty back to the prior, and for a
 * while only the current learnt. */
static void current_changed(swim_estimator *e)
{
    reset_current(e, e->set.current_sigma * e->set.current_sigma);
    e->current_only = CHANGE_CYCLES;
}

int swim_estimator_share_current(swim_estimator *e, double current_x, double current_y,
                                 double sigma)
{
    double own = sqrt(fmax(e->P[SWIM_EST_CX][SWIM_EST_CX], e->P[SWIM_EST_CY][SWIM_EST_CY]));
    if (!(isfinite(current_x) && isfinite(current_y) && sigma > 0 && own > 2 * sigma))
        return 0;
    reset_current(e, sigma * sigma);
    e->x[SWIM_EST_CX] = current_x;
    e->x[SWIM_EST_CY] = current_y;
    e->shared++;
    return 1;
}

void swim_estimator_current_changed(swim_estimator *e)
{
    e->changes++;
    current_changed(e);
}

/* Huber: an innovation beyond 4 sigma counts as one at 4 sigma (its
 * noise scaled up by z / 4); S again with that noise. */
static void down_weight(const double r[3], double R[3][3], const double H[3][SWIM_EST_N],
                        const double PHt[SWIM_EST_N][3], double S[3][3])
{
    double w[3];
    for (int a = 0; a < 3; a++) {
        double z = fabs(r[a]) / sqrt(S[a][a]);
        w[a] = z > 4 ? sqrt(z / 4) : 1;
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            R[a][b] *= w[a] * w[b];
    innovation_cov(R, H, PHt, S);
}

/* A gain with held rows is not the optimal one: Joseph's form,
 * (I - K H) P (I - K H)^T + K R K^T, stays the covariance it is. */
static void joseph_update(const swim_estimator *e, double K[SWIM_EST_N][3],
                          double H[3][SWIM_EST_N], double R[3][3],
                          double P[SWIM_EST_N][SWIM_EST_N])
{
    const int n = SWIM_EST_N;
    double A[SWIM_EST_N][SWIM_EST_N], AP[SWIM_EST_N][SWIM_EST_N];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            A[i][j] = (i == j) - (K[i][0] * H[0][j] + K[i][1] * H[1][j] + K[i][2] * H[2][j]);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double v = 0;
            for (int k = 0; k < n; k++)
                v += A[i][k] * e->P[k][j];
            AP[i][j] = v;
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double v = 0;
            for (int k = 0; k < n; k++)
                v += AP[i][k] * A[j][k];
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++)
                    v += K[i][a] * R[a][b] * K[j][b];
            P[i][j] = v;
        }
}

/* A cycle whose pose was lost keeps its rows of the Jacobian (and its
 * model's variance: the change of gait's part) for the next one seen,
 * whose displacement from the predicted pose holds its error as well; the
 * cycle seen takes them and starts again. */
static void take_unseen(swim_estimator *e, const swim_est_prediction *p,
                        const swim_est_measurement *m, double H[3][SWIM_EST_N], double R[3][3])
{
    if (!m->has_position) {
        double t = e->set.transient_sigma * p->gait_change;
        for (int a = 0; a < 2; a++)
            for (int k = 0; k < SWIM_EST_N; k++)
                e->unseen_H[a][k] += H[1 + a][k];
        e->unseen_var += t * t;
        return;
    }
    for (int a = 0; a < 2; a++) {
        for (int k = 0; k < SWIM_EST_N; k++)
            H[1 + a][k] += e->unseen_H[a][k];
        R[1 + a][1 + a] += e->unseen_var;
    }
    memset(e->unseen_H, 0, sizeof e->unseen_H);
    e->unseen_var = 0;
}

/* A pose seen: the last one's error is now this one's was, and this one's
 * a new unknown of the tracker's noise, known to no other estimate. */
static void next_pose(swim_estimator *e)
{
    const int n = SWIM_EST_N, a[2] = {SWIM_EST_LAST_X, SWIM_EST_LAST_Y},
              b[2] = {SWIM_EST_POSE_X, SWIM_EST_POSE_Y};
    for (int i = 0; i < 2; i++) {
        e->x[a[i]] = e->x[b[i]];
        for (int j = 0; j < n; j++)
            e->P[a[i]][j] = e->P[b[i]][j];
    }
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < n; j++)
            e->P[j][a[i]] = e->P[a[i]][j];
    for (int i = 0; i < 2; i++) {
        e->P[a[i]][a[0]] = e->P[b[i]][b[0]];
        e->P[a[i]][a[1]] = e->P[b[i]][b[1]];
    }
    double s = swim_est_pose_noise(e);
    for (int i = 0; i < 2; i++) {
        e->x[b[i]] = 0;
        for (int j = 0; j < n; j++)
            e->P[b[i]][j] = e->P[j][b[i]] = 0;
        e->P[b[i]][b[i]] = s * s;
        if (!e->poses_seen) /* the first: the pose before it as unknown */
            e->P[a[i]][a[i]] = s * s;
    }
    e->poses_seen = 1;
}

/* The tracker's noise taken from the innovations, ten cycles in: the
 * robot's scales and the bias learnt so far were learnt from poses
 * weighed as if far better than they are, so they start again from their
 * prior (the current, which the first cycles' larger steps tell, is kept). */
static void noise_now_known(swim_estimator *e)
{
    const int again[] = {SWIM_EST_TURN_SCALE, SWIM_EST_TURN_OFFSET, SWIM_EST_SPEED_SCALE,
                         SWIM_EST_HEADING_BIAS};
    for (size_t a = 0; a < sizeof again / sizeof again[0]; a++) {
        int i = again[a];
        double sg = prior_sigma(&e->set, i);
        e->x[i] = i == SWIM_EST_TURN_SCALE || i == SWIM_EST_SPEED_SCALE ? 1 : 0;
        for (int j = 0; j < SWIM_EST_N; j++)
            e->P[i][j] = e->P[j][i] = 0;
        e->P[i][i] = sg * sg;
    }
    e->noise_taken = 1;
}

/* How a cycle is taken: a new one, one taken again after a change was
 * found in it, or the newest taken again (its noise measured once). */
enum { TAKE_NEW, TAKE_AGAIN, TAKE_NEWEST };

static void rewind_to_change(swim_estimator *e, int onset);

/* The cycle about to be taken, as the filter is before it, kept in the
 * change detector's window. */
static void remember(swim_estimator *e, const swim_est_prediction *p, const swim_est_measurement *m)
{
    memmove(&e->window[1], &e->window[0], sizeof e->window[0] * (SWIM_EST_WINDOW - 1));
    struct swim_est_past *w = &e->window[0];
    memcpy(w->x, e->x, sizeof w->x);
    memcpy(w->P, e->P, sizeof w->P);
    memcpy(w->unseen_H, e->unseen_H, sizeof w->unseen_H);
    w->unseen_var = e->unseen_var;
    w->p = *p;
    w->m = *m;
    if (e->window_n < SWIM_EST_WINDOW)
        e->window_n++;
}

/* The cycle's innovation r, its noise R and Jacobian H (with the lost
 * cycles' rows and the poses' errors), P H^T and S; r_model the
 * innovation of the model alone, on which the noise is measured. */
static void innovation_of(swim_estimator *e, const swim_est_prediction *p,
                          const swim_est_measurement *m, double r[3], double r_model[3],
                          double R[3][3], double H[3][SWIM_EST_N], double PHt[SWIM_EST_N][3],
                          double S[3][3])
{
    double h[3], turn[2];
    model(e->x, p, m, h, H, turn);
    r[0] = swim_wrap_angle(m->heading_change - h[0]);
    r[1] = m->dx - h[1];
    r[2] = m->dy - h[2];
    memcpy(r_model, r, 3 * sizeof r[0]);
    measurement_noise(e, p, m, turn, r, R);
    take_unseen(e, p, m, H, R);
    if (m->has_position) { /* a displacement: this pose's error less the last one's */
        r[1] -= e->x[SWIM_EST_POSE_X] - e->x[SWIM_EST_LAST_X];
        r[2] -= e->x[SWIM_EST_POSE_Y] - e->x[SWIM_EST_LAST_Y];
        H[1][SWIM_EST_POSE_X] = H[2][SWIM_EST_POSE_Y] = 1;
        H[1][SWIM_EST_LAST_X] = H[2][SWIM_EST_LAST_Y] = -1;
    }
    p_ht(e->P, H, PHt);
    innovation_cov(R, H, PHt, S);
}

/* The newest cycle's position innovation into the window, and the onset
 * of a change it completes (0: none). With the noise tuned, no change is
 * looked for before it is measured (or told at rest): a noisier tracker
 * than position_sigma says would be a change every cycle, whose opened
 * current then hides the noise. */
static int change_found(swim_estimator *e, const swim_est_measurement *m, const double r[3],
                        const double S[3][3])
{
    const swim_estimator_settings *s = &e->set;
    if (!(s->change_detect && m->has_position && swim_est_noise_known(e)))
        return 0;
    struct swim_est_past *w = &e->window[0];
    w->r[0] = r[1];
    w->r[1] = r[2];
    w->S[0] = S[1][1];
    w->S[1] = S[1][2];
    w->S[2] = S[2][2];
    return change_onset(e);
}

/* The Kalman update with innovation r: the gain (after a change, the
 * speed scale, the bias and the gradient held: their rows of K zero,
 * their covariance kept, since a step in time is not the robot, nor water
 * that varies along the way), the estimate and its covariance; 0 when S
 * is singular and nothing was learnt. */
static int apply_gain(swim_estimator *e, const double r[3], double R[3][3],
                       double H[3][SWIM_EST_N], const double PHt[SWIM_EST_N][3],
                       const double S[3][3])
{
    const int n = SWIM_EST_N;
    double Si[3][3];
    if (!invert3(S, Si))
        return 0;
    int held[SWIM_EST_N] = {0};
    if (e->current_only > 0) {
        e->current_only--;
        held[SWIM_EST_SPEED_SCALE] = held[SWIM_EST_HEADING_BIAS] = 1;
        for (int g = SWIM_EST_GXX; g <= SWIM_EST_GYY; g++)
            held[g] = 1;
    }
    double K[SWIM_EST_N][3];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 3; j++)
            K[i][j] = held[i] ? 0
                              : PHt[i][0] * Si[0][j] + PHt[i][1] * Si[1][j] + PHt[i][2] * Si[2][j];
    for (int i = 0; i < n; i++)
        e->x[i] += K[i][0] * r[0] + K[i][1] * r[1] + K[i][2] * r[2];
    clamp_state(e->x);
    double P[SWIM_EST_N][SWIM_EST_N];
    if (held[SWIM_EST_SPEED_SCALE])
        joseph_update(e, K, H, R, P);
    else /* P = (I - K H) P, symmetrised: the optimal gain's update */
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++)
                P[i][j] = e->P[i][j] -
                          (K[i][0] * PHt[j][0] + K[i][1] * PHt[j][1] + K[i][2] * PHt[j][2]);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            e->P[i][j] = 0.5 * (P[i][j] + P[j][i]);
    return 1;
}

static void take_cycle(swim_estimator *e, const swim_est_prediction *p,
                       const swim_est_measurement *m, int how)
{
    if (how == TAKE_NEW)
        remember(e, p, m);
    random_walk(e);
    if (m->has_position)
        next_pose(e);
    if (!e->noise_taken && swim_est_pose_noise(e) > 0 && e->rest_noise <= 0)
        noise_now_known(e);
    double r[3], r_model[3], R[3][3], H[3][SWIM_EST_N], PHt[SWIM_EST_N][3], S[3][3];
    innovation_of(e, p, m, r, r_model, R, H, PHt, S);
    int onset = how == TAKE_NEW ? change_found(e, m, r, S) : 0;
    if (onset) {
        rewind_to_change(e, onset);
        return;
    }
    down_weight(r, R, H, PHt, S);
    if (how != TAKE_AGAIN)
        swim_est_measure_noise(e, m, r_model);
    if (!apply_gain(e, r, R, H, PHt, S))
        return;
    if (how != TAKE_AGAIN)
        e->updates++;
    swim_estimator_moved(e, m->dx, m->dy);
}

/* A change of the current found in the last onset cycles: the filter back
 * to where it was before them, the current's uncertainty opened, and the
 * cycles taken again, so that what they showed goes to the water and not
 * to the robot's scales and bias (as it did while the change was not yet
 * seen); 12 cycles more with only the current learnt. */
static void rewind_to_change(swim_estimator *e, int onset)
{
    struct swim_est_past w[SWIM_EST_WINDOW];
    memcpy(w, e->window, sizeof w);
    const struct swim_est_past *from = &w[onset - 1];
    memcpy(e->x, from->x, sizeof e->x);
    memcpy(e->P, from->P, sizeof e->P);
    memcpy(e->unseen_H, from->unseen_H, sizeof e->unseen_H);
    e->unseen_var = from->unseen_var;
    e->window_n = 0;
    e->changes++;
    current_changed(e);
    for (int i = onset - 1; i >= 0; i--)
        take_cycle(e, &w[i].p, &w[i].m, i ? TAKE_AGAIN : TAKE_NEWEST);
    e->current_only = CHANGE_CYCLES;
}

void swim_estimator_update(swim_estimator *e, const swim_est_prediction *p,
                           const swim_est_measurement *m)
{
    take_cycle(e, p, m, TAKE_NEW);
}

void swim_estimator_moved(swim_estimator *e, double dx, double dy)
{
    /* c' = c + G d: x' = F x, P' = F P F^T, F the identity but for the
     * current's rows (the gradient's columns: d) */
    const int n = SWIM_EST_N;
    if (!(isfinite(dx) && isfinite(dy)))
        return;
    e->x[SWIM_EST_CX] += e->x[SWIM_EST_GXX] * dx + e->x[SWIM_EST_GXY] * dy;
    e->x[SWIM_EST_CY] += e->x[SWIM_EST_GYX] * dx + e->x[SWIM_EST_GYY] * dy;
    clamp_state(e->x);
    const int rows[2] = {SWIM_EST_CX, SWIM_EST_CY}, g[2][2] = {{SWIM_EST_GXX, SWIM_EST_GXY},
                                                              {SWIM_EST_GYX, SWIM_EST_GYY}};
    double FP[2][SWIM_EST_N]; /* the current's rows of F P */
    for (int a = 0; a < 2; a++)
        for (int j = 0; j < n; j++)
            FP[a][j] = e->P[rows[a]][j] + dx * e->P[g[a][0]][j] + dy * e->P[g[a][1]][j];
    /* (F P F^T): the current's rows and columns from F P, the rest kept */
    double cc[2][2];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
            cc[a][b] = FP[a][rows[b]] + dx * FP[a][g[b][0]] + dy * FP[a][g[b][1]];
    for (int a = 0; a < 2; a++)
        for (int j = 0; j < n; j++)
            e->P[rows[a]][j] = e->P[j][rows[a]] = FP[a][j];
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
            e->P[rows[a]][rows[b]] = cc[a][b];
}

swim_status swim_estimator_update_iterated(swim_estimator *e, const double z[3],
                                           const double R[3][3], const int *held,
                                           swim_est_model f, void *ctx, int iterations)
{
    const int n = SWIM_EST_N;
    swim_estimator prior = *e; /* a failure leaves the filter as it was */
    e->window_n = 0;          /* a change is looked for in the cycles after */
    random_walk(e);
    double x[SWIM_EST_N], K[SWIM_EST_N][3], H[3][SWIM_EST_N], Rm[3][3];
    memcpy(x, e->x, sizeof x);
    memcpy(Rm, R, sizeof Rm);
    for (int it = 0; it < iterations; it++) {
        double h[3], r[3], PHt[SWIM_EST_N][3], S[3][3], Si[3][3];
        swim_status st = f(ctx, x, h, H);
        if (st == SWIM_OK) {
            /* r = z - h(x_i) - H (x_0 - x_i): the innovation about the prior */
            for (int a = 0; a < 3; a++) {
                r[a] = a == 0 ? swim_wrap_angle(z[0] - h[0]) : z[a] - h[a];
                for (int k = 0; k < n; k++)
                    r[a] -= H[a][k] * (e->x[k] - x[k]);
            }
            p_ht(e->P, H, PHt);
            innovation_cov(Rm, H, PHt, S);
            if (!invert3(S, Si))
                st = SWIM_ERR_INVALID;
        }
        if (st != SWIM_OK) {
            *e = prior;
            return st;
        }
        for (int i = 0; i < n; i++) {
            int learn = !(held && held[i]);
            x[i] = e->x[i];
            for (int a = 0; a < 3; a++) {
                K[i][a] = learn ? PHt[i][0] * Si[0][a] + PHt[i][1] * Si[1][a] +
                                      PHt[i][2] * Si[2][a]
                                : 0;
                x[i] += K[i][a] * r[a];
            }
        }
        clamp_state(x);
    }
    /* Joseph's form at the last linearisation: the gain with held rows is
     * not the optimal one */
    double P[SWIM_EST_N][SWIM_EST_N];
    joseph_update(e, K, H, Rm, P);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            e->P[i][j] = 0.5 * (P[i][j] + P[j][i]);
    memcpy(e->x, x, sizeof x);
    e->updates++;
    return SWIM_OK;
}
