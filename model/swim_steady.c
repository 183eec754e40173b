/* The periodic steady state of one gait: the stroboscopic map and its
 * fixed point by Broyden, Newton or forward iteration. */
#include "swim_steady.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_geom.h"
/* In the order of swim_steady_method. */
static const struct {
    const char *name;
} method_names[] = {{"broyden"}, {"newton"}, {"forward"}};
const swim_names swim_steady_methods = SWIM_NAMES(method_names);

const char *swim_steady_method_name(swim_steady_method m)
{
    return (size_t)m < swim_steady_methods.count ? swim_names_name(&swim_steady_methods, m) : "?";
}

void swim_steady_settings_default(swim_steady_settings *s)
{
    s->method = SWIM_STEADY_BROYDEN;
    s->residual = 1e-9;
    s->max_iterations = 20;
    s->max_cycles = 400;
    swim_sim_settings_default(&s->sim);
    /* P(z) must be smooth well below the residual asked for. */
    s->sim.rtol = 1e-11;
    s->sim.atol = 1e-13;
    s->sim.sample_dt = 0;
}

#define STEADY(f) offsetof(swim_steady_settings, f)
static const swim_key steady_keys[] = {
    SWIM_KEY_E("method", STEADY(method), &swim_steady_methods, "the steady-state solver"),
    SWIM_KEY_R("residual", STEADY(residual), 1.0, 1e-13, 1e-2, 0, "SI", "max |P(z) - z|, SI units"),
    SWIM_KEY_N("integrator", STEADY(sim.integrator), &swim_ode_names,
               "the integrator while identifying"),
    SWIM_KEY_R("rtol", STEADY(sim.rtol), 1.0, 1e-14, 1e-3, 0, "1", "relative tolerance"),
    SWIM_KEY_R("atol", STEADY(sim.atol), 1.0, 1e-16, 1e-3, 0, "1", "absolute tolerance"),
    SWIM_KEY_I("max_cycles", STEADY(max_cycles), 1, 100000, "cycles", "cycles per map point"),
};
const swim_key_table swim_steady_keys = SWIM_KEY_TABLE(steady_keys);

swim_status swim_steady_settings_validate(const swim_steady_settings *s, const char **bad_key,
                                          char *why, size_t size)
{
    swim_status st = swim_keys_validate(&swim_steady_keys, s, bad_key, why, size);
    if (st == SWIM_OK && s->max_iterations < 1) {
        *bad_key = "method";
        snprintf(why, size, "max_iterations %d must be 1 or more", s->max_iterations);
        st = SWIM_ERR_INVALID;
    }
    return st;
}

SWIM_SECTION_DEFAULTS(steady, swim_steady_settings_default)

SWIM_SECTION_VALIDATE(steady, swim_steady_settings_validate)

const swim_section_part swim_steady_part = {"map", &swim_steady_keys, NULL, 0, steady_defaults,
                                            steady_ok};

swim_status swim_steady_speed_bound(const swim_robot *robot, const swim_servo *servo,
                                    const swim_steady_settings *set, double *speed)
{
    swim_sim sim;
    swim_status st = swim_steady_sim_init(&sim, robot, servo->amplitude, set);
    double top = servo->max_rate / servo->amplitude, rest[SWIM_Z_MAX] = {0};
    swim_steady_cycle c;
    if (st == SWIM_OK)
        st = swim_steady_solve(&sim, set, top, top, rest, NULL, &c);
    swim_sim_free(&sim);
    if (st == SWIM_OK)
        *speed = 1.05 * c.speed;
    return st;
}

int swim_steady_dim(const swim_robot *robot)
{
    return robot->flap_open_time > 0 ? 4 : 3;
}

void swim_steady_memory_init(swim_steady_memory *m, int n)
{
    memset(m, 0, sizeof *m);
    m->n = n;
}

void swim_steady_rest(int n, double *z)
{
    for (int i = 0; i < n; i++)
        z[i] = 0.0;
}

swim_status swim_steady_sim_init(swim_sim *sim, const swim_robot *robot, double amplitude,
                                 const swim_steady_settings *set)
{
    swim_pose origin = {0, 0, 0};
    swim_sim_settings ss = set->sim;
    ss.sample_dt = 0;
    return swim_sim_init(sim, robot, amplitude, &ss, origin);
}

swim_status swim_steady_strobe(swim_sim *sim, double omega1, double omega2, const double *z,
                               double *z_next, swim_cycle *cyc)
{
    swim_pose origin = {0, 0, 0};
    swim_sim_reset(sim, origin);
    int dim = swim_steady_dim(&sim->robot);
    double s[SWIM_S_COUNT] = {0};
    s[SWIM_S_H] = z[0];
    s[SWIM_S_VX] = z[1]; /* theta = 0: body frame = world frame */
    s[SWIM_S_VY] = z[2];
    if (dim > 3)
        s[SWIM_S_FLAP] = z[3];
    swim_sim_set_state_si(sim, s);
    swim_cycle c;
    swim_status st = swim_sim_cycle(sim, omega1, omega2, NULL, &c);
    if (st != SWIM_OK)
        return st;
    const double *e = c.state_end;
    double ct = cos(e[SWIM_S_THETA]), sn = sin(e[SWIM_S_THETA]);
    z_next[0] = e[SWIM_S_H];
    z_next[1] = ct * e[SWIM_S_VX] + sn * e[SWIM_S_VY];
    z_next[2] = -sn * e[SWIM_S_VX] + ct * e[SWIM_S_VY];
    if (dim > 3)
        z_next[3] = e[SWIM_S_FLAP];
    if (cyc)
        *cyc = c;
    return SWIM_OK;
}

static double max_abs_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* Solves (I - B) x = r by Gaussian elimination with partial pivoting;
 * returns 0 when singular. */
static int solve_shifted(int n, double B[SWIM_Z_MAX][SWIM_Z_MAX],
                         const double *r, double *x)
{
    double M[SWIM_Z_MAX][SWIM_Z_MAX + 1];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            M[i][j] = (i == j) - B[i][j];
        M[i][n] = r[i];
    }
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(M[i][k]) > fabs(M[p][k]))
                p = i;
        if (!(fabs(M[p][k]) > 1e-12))
            return 0;
        for (int j = 0; j <= n; j++) {
            double t = M[k][j];
            M[k][j] = M[p][j];
            M[p][j] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = M[i][k] / M[k][k];
            for (int j = k; j <= n; j++)
                M[i][j] -= f * M[k][j];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = M[i][n];
        for (int j = i + 1; j < n; j++)
            s -= M[i][j] * x[j];
        x[i] = s / M[i][i];
    }
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return 0;
    return 1;
}

/* The solver's running state: the best point so far and its image. */
typedef struct {
    swim_sim *sim;
    const swim_steady_settings *set;
    double w1, w2;
    int n, cycles;
    double z[SWIM_Z_MAX], pz[SWIM_Z_MAX], residual;
    swim_cycle cycle;       /* the cycle that started at z */
} solver;

static swim_status evaluate(solver *s, const double *z, double *pz,
                            swim_cycle *c)
{
    s->cycles++;
    return swim_steady_strobe(s->sim, s->w1, s->w2, z, pz, c);
}

/* Simulates the cycle from z and makes z the current point. */
static swim_status accept(solver *s, const double *z_in)
{
    double z[SWIM_Z_MAX] = {0}, pz[SWIM_Z_MAX] = {0};
    memcpy(z, z_in, sizeof(double) * s->n); /* z_in may be s->pz */
    swim_cycle c;
    swim_status st = evaluate(s, z, pz, &c);
    if (st != SWIM_OK)
        return st;
    memcpy(s->z, z, sizeof s->z);
    memcpy(s->pz, pz, sizeof s->pz);
    s->residual = max_abs_diff(pz, z, s->n);
    s->cycle = c;
    return SWIM_OK;
}

static int done(const solver *s)
{
    return s->residual <= s->set->residual || s->cycles >= s->set->max_cycles;
}

/* Quasi-Newton on G(z) = P(z) - z with B ~ P'(z): z+ = z + (I - B)^-1 G(z).
 * B = 0 is forward iteration; the rank-one update learns P' from each step.
 * A step that does not reduce the residual is kept as data for B but the
 * iteration falls back to a forward step from the better point. */
static swim_status broyden(solver *s, swim_steady_memory *mem)
{
    int n = s->n;
    for (int it = 0; it < s->set->max_iterations && !done(s); it++) {
        double r[SWIM_Z_MAX] = {0}, dz[SWIM_Z_MAX] = {0}, z1[SWIM_Z_MAX] = {0},
               pz1[SWIM_Z_MAX] = {0};
        for (int i = 0; i < n; i++)
            r[i] = s->pz[i] - s->z[i];
        if (!solve_shifted(n, mem->jacobian, r, dz)) {
            swim_steady_memory_init(mem, n);
            memcpy(dz, r, sizeof dz);
        }
        for (int i = 0; i < n; i++)
            z1[i] = s->z[i] + dz[i];
        swim_cycle c;
        swim_status st = evaluate(s, z1, pz1, &c);
        if (st != SWIM_OK)
            return st;
        /* B += (y - B s) s^T / (s^T s), y = P(z1) - P(z) */
        double ss = 0;
        for (int i = 0; i < n; i++)
            ss += dz[i] * dz[i];
        if (ss > 0) {
            for (int i = 0; i < n; i++) {
                double bs = 0;
                for (int j = 0; j < n; j++)
                    bs += mem->jacobian[i][j] * dz[j];
                double y = pz1[i] - s->pz[i];
                for (int j = 0; j < n; j++)
                    mem->jacobian[i][j] += (y - bs) * dz[j] / ss;
            }
        }
        double res1 = max_abs_diff(pz1, z1, n);
        if (res1 < s->residual) {
            memcpy(s->z, z1, sizeof s->z);
            memcpy(s->pz, pz1, sizeof s->pz);
            s->residual = res1;
            s->cycle = c;
        } else {
            swim_steady_memory_init(mem, n);
        }
    }
    return SWIM_OK;
}

/* Newton shooting: P' by forward differences (n cycles), then a full step. */
static swim_status newton(solver *s)
{
    int n = s->n;
    for (int it = 0; it < s->set->max_iterations && !done(s); it++) {
        swim_steady_memory m;
        swim_steady_memory_init(&m, n);
        for (int j = 0; j < n; j++) {
            double zp[SWIM_Z_MAX], pzp[SWIM_Z_MAX] = {0};
            memcpy(zp, s->z, sizeof zp);
            double d = 1e-6 * fmax(1.0, fabs(zp[j]));
            zp[j] += d;
            swim_status st = evaluate(s, zp, pzp, NULL);
            if (st != SWIM_OK)
                return st;
            for (int i = 0; i < n; i++)
                m.jacobian[i][j] = (pzp[i] - s->pz[i]) / d;
        }
        double r[SWIM_Z_MAX] = {0}, dz[SWIM_Z_MAX] = {0}, z1[SWIM_Z_MAX] = {0};
        for (int i = 0; i < n; i++)
            r[i] = s->pz[i] - s->z[i];
        if (!solve_shifted(n, m.jacobian, r, dz))
            memcpy(dz, r, sizeof dz);
        for (int i = 0; i < n; i++)
            z1[i] = s->z[i] + dz[i];
        double prev = s->residual;
        solver keep = *s;
        swim_status st = accept(s, z1);
        if (st != SWIM_OK)
            return st;
        if (!(s->residual < prev)) { /* keep the better point, stop Newton */
            int spent = s->cycles;
            *s = keep;
            s->cycles = spent;
            break;
        }
    }
    return SWIM_OK;
}

static swim_status forward(solver *s)
{
    while (!done(s)) {
        swim_status st = accept(s, s->pz);
        if (st != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}

swim_status swim_steady_solve(swim_sim *sim, const swim_steady_settings *set, double omega1,
                              double omega2, const double *z0, swim_steady_memory *memory,
                              swim_steady_cycle *out)
{
    solver s;
    memset(&s, 0, sizeof s);
    s.sim = sim;
    s.set = set;
    const swim_robot *robot = &sim->robot;
    double amplitude = sim->amplitude;
    s.w1 = omega1;
    s.w2 = omega2;
    s.n = swim_steady_dim(robot);
    swim_steady_memory local;
    if (!memory || memory->n != s.n) {
        swim_steady_memory_init(&local, s.n);
        if (memory)
            *memory = local;
    }
    swim_steady_memory *mem = memory ? memory : &local;

    swim_status st = accept(&s, z0);
    if (st == SWIM_OK && set->method == SWIM_STEADY_BROYDEN)
        st = broyden(&s, mem);
    else if (st == SWIM_OK && set->method == SWIM_STEADY_NEWTON)
        st = newton(&s);
    if (st == SWIM_OK)
        st = forward(&s); /* the fallback; a no-op once converged */
    if (st != SWIM_OK)
        return st;

    const swim_cycle *c = &s.cycle;
    memset(out, 0, sizeof *out);
    out->omega1 = omega1;
    out->omega2 = omega2;
    out->period = c->t_end - c->t_start;
    out->dtheta = c->state_end[SWIM_S_THETA] - c->state_start[SWIM_S_THETA];
    out->offset = c->theta_mean - c->theta_start;
    double hm = c->theta_mean;
    double dx = c->state_end[SWIM_S_X] - c->state_start[SWIM_S_X];
    double dy = c->state_end[SWIM_S_Y] - c->state_start[SWIM_S_Y];
    swim_to_heading_frame(hm, dx, dy, &out->dforward, &out->dlateral);
    out->speed = sqrt(dx * dx + dy * dy) / out->period;
    out->rocking = 0.5 * (c->theta_max - c->theta_min);
    out->peak_rate = fabs(amplitude) * fmax(omega1, omega2);
    out->effort = swim_gait_cycle_effort(amplitude, omega1, omega2);
    out->residual = s.residual;
    out->cycles = s.cycles;
    out->converged = s.residual <= set->residual;
    memcpy(out->z, s.z, sizeof out->z);
    return SWIM_OK;
}
