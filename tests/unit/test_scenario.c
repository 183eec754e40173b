/* Scenario parsing: values land in SI units, defaults fill the rest, and
 * every bad input gets one message naming file:line, section and key. */
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_scenario.h"

static swim_status load(const char *text, const char *const *ov, int n_ov,
                        swim_scenario *sc, swim_error *err)
{
    swim_ini ini;
    swim_ini_init(&ini);
    swim_status st = swim_ini_read_string(&ini, "t.ini", text, err);
    for (int i = 0; st == SWIM_OK && i < n_ov; i++)
        st = swim_ini_override(&ini, ov[i], swim_scenario_key_repeatable, err);
    if (st == SWIM_OK)
        st = swim_scenario_from_ini(&ini, sc, err);
    swim_ini_free(&ini);
    return st;
}

static void values_arrive_in_si_units(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    const char *text = "[robot]\npreset = paper\nmass = 1.5 ; kg\n"
                       "flap_open_deg = 30\n[servo]\namplitude_deg = 40\n"
                       "[gait]\nsegment = 5 5 3\nsegment = 6 2.5 4\n"
                       "[sim]\nrtol = 1e-9\nform = nondimensional\nintegrator = dopri5\n"
                       "[initial]\nx = 1\ny = -2\nheading_deg = 90\n";
    assert_int_equal(load(text, NULL, 0, &sc, &err), SWIM_OK);
    assert_near(sc.robot.mass, 1.5, 0);
    assert_near(sc.robot.flap_open, 30 * DEG, 1e-15);
    assert_near(sc.servo.amplitude, 40 * DEG, 1e-15);
    assert_int_equal(sc.gait.n_segments, 2);
    assert_near(sc.gait.segment[1].omega2, 2.5, 0);
    assert_int_equal(sc.gait.segment[1].cycles, 4);
    assert_near(sc.gait.amplitude, 40 * DEG, 1e-15);
    assert_near(sc.sim.rtol, 1e-9, 0);
    assert_int_equal(sc.sim.form, SWIM_FORM_NONDIMENSIONAL);
    assert_ptr_equal(sc.sim.integrator, swim_ode_dopri5);
    assert_ptr_equal(sc.steady.sim.integrator, swim_ode_rk8pd); /* the default */
    assert_near(sc.sim.omega_ref, 5.0, 0);
    assert_near(sc.initial.theta, M_PI / 2, 1e-15);
    /* the map spans the servo's range unless told otherwise */
    assert_near(sc.map_grid.omega_max, 5.8 / (40 * DEG), 1e-12);
    assert_int_equal(sc.map_grid.points, 41);
    assert_near(sc.initial.y, -2, 0);
}

static void empty_file_is_the_paper_preset(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    swim_robot paper;
    swim_robot_preset("paper", &paper);
    assert_int_equal(load("", NULL, 0, &sc, &err), SWIM_OK);
    assert_memory_equal(&sc.robot, &paper, sizeof paper);
    assert_int_equal(sc.gait.n_segments, 1);
    assert_near(sc.gait.segment[0].omega1, 5.0, 0);
    assert_int_equal(sc.gait.segment[0].cycles, 20);
    assert_near(sc.servo.max_rate, 5.8, 0);

    /* flap_arm follows flap_length unless given */
    assert_int_equal(load("[robot]\nflap_length = 0.5\n", NULL, 0, &sc, &err), SWIM_OK);
    assert_near(sc.robot.flap_arm, 0.25, 1e-15);
    assert_int_equal(load("[robot]\nflap_length = 0.5\nflap_arm = 0.1\n", NULL, 0,
                          &sc, &err), SWIM_OK);
    assert_near(sc.robot.flap_arm, 0.1, 0);
}

typedef struct {
    const char *text;
    const char *message; /* the error must start with this */
} bad_case;

static const bad_case bad_cases[] = {
    {"[robot]\nmass = -1\n", "t.ini:2: [robot] mass: -1 is out of range"},
    {"[robot]\nmass = 0\n", "t.ini:2: [robot] mass: 0 is out of range"},
    {"[robot]\n\nmass = nan\n", "t.ini:3: [robot] mass: 'nan' is not a finite decimal number"},
    {"[robot]\nradius = inf\n", "t.ini:2: [robot] radius: 'inf' is not a finite decimal number"},
    {"[robot]\nradius = 1e999\n", "t.ini:2: [robot] radius: '1e999' is not a finite decimal number"},
    {"[robot]\nradius = 0.08m\n", "t.ini:2: [robot] radius: '0.08m' is not a finite decimal number"},
    {"[robot]\nradius =\n", "t.ini:2: [robot] radius: '' is not a finite decimal number"},
    {"[robot]\nradius = 1e9\n", "t.ini:2: [robot] radius: 1e+09 is out of range"},
    {"[robot]\ninertia_ratio = 0\n", "t.ini:2: [robot] inertia_ratio: 0 is out of range"},
    {"[controller]\nxtol_rel = 0.9\n", "t.ini:2: [controller] xtol_rel: 0.9 is out of range"},
    {"[robot]\ninertia_ratio = 1.01\n", "t.ini:2: [robot] inertia_ratio: 1.01 is out of range"},
    {"[robot]\nflap_location_deg = 95\n", "t.ini:2: [robot] flap_location_deg: 95 is out of range"},
    {"[robot]\nflap_location_deg = 60\nflap_open_deg = 40\n",
     "t.ini:3: [robot] flap_open_deg: flap_location_deg + flap_open_deg must not exceed 90 "
     "(with [robot] flap_location_deg at t.ini:2)"},
    /* a constraint between keys is named at the key given last */
    {"[robot]\nflap_open_deg = 40\nflap_location_deg = 60\n",
     "t.ini:3: [robot] flap_location_deg: flap_location_deg + flap_open_deg must not exceed 90 "
     "(with [robot] flap_open_deg at t.ini:2)"},
    {"[gait]\nomega2 = 8\n", "t.ini:2: [gait] omega2: servo rate A*max(omega1, omega2)"},
    {"[gait]\nomega1 = 7\n[servo]\nmax_rate = 5\n",
     "t.ini:4: [servo] max_rate: servo rate A*max(omega1, omega2) = 5.498 rad/s exceeds max_rate "
     "5 rad/s (omega <= 6.366 rad/s at this A) (with [gait] omega1 at t.ini:2, [servo] "
     "amplitude_deg (default))"},
    {"[gait]\ncycles = 1000000\n[sim]\nsample_dt = 1e-5\n",
     "t.ini:4: [sim] sample_dt: a row every 1e-05 s over 1.257e+06 s of swimming is about "
     "2.01e+07 MB of trajectory, above [sim] max_output_mb = 2000 (with [sim] max_output_mb "
     "(default), [gait] cycles at t.ini:2)"},
    {"[waypoints]\nwp = 0 1\n[sim]\nsample_dt = 1e-5\n[run]\nmax_time = 2000\n",
     "t.ini:6: [run] max_time: a row every 1e-05 s over 2000 s"},
    {"[robot]\nmass = 0x1p3\n", "t.ini:2: [robot] mass: '0x1p3' is not a finite decimal number"},
    {"[map]\npoints = 0x10\n", "t.ini:2: [map] points: '0x10' is not a whole number"},
    {"[robot]\nlift_coeff = -0.1\n", "t.ini:2: [robot] lift_coeff: -0.1 is out of range"},
    {"[robot]\nflap_open_time = -1\n", "t.ini:2: [robot] flap_open_time: -1 is out of range"},
    {"[robot]\npreset = lab\n", "t.ini:2: [robot] preset: unknown preset 'lab'"},
    {"[robot]\nmasss = 1\n", "t.ini:2: [robot] masss: unknown key (did you mean mass?) (known: preset, mass,"},
    {"[robto]\nmass = 1\n", "t.ini:2: [robto]: unknown section"},
    {"[robot]\nmass = 1\nmass = 2\n", "t.ini:3: [robot] mass: duplicate key (first given at t.ini:2)"},
    {"[robot]\nmass 1.0\n", "t.ini:2: malformed line"},
    {"[robot\nmass = 1\n", "t.ini:1: malformed line"},
    {"mass = 1\n", "t.ini:1: key 'mass' before any [section]"},
    {"[servo]\namplitude_deg = 0\n", "t.ini:2: [servo] amplitude_deg: 0 is out of range"},
    {"[servo]\nmax_rate = -5\n", "t.ini:2: [servo] max_rate: -5 is out of range"},
    {"[gait]\nomega1 = 8\n", "t.ini:2: [gait] omega1: servo rate A*max(omega1, omega2)"},
    {"[gait]\nomega1 = 0\n", "t.ini:2: [gait] omega1: 0 rad/s is out of range"},
    {"[gait]\ncycles = 2.5\n", "t.ini:2: [gait] cycles: '2.5' is not a whole number"},
    {"[gait]\ncycles = 0\n", "t.ini:2: [gait] cycles: '0' is not a whole number"},
    {"[gait]\nsegment = 5 5\n", "t.ini:2: [gait] segment: '5 5' is not 'omega1 omega2 cycles'"},
    {"[gait]\nsegment = 5 5 2 1\n", "t.ini:2: [gait] segment: '5 5 2 1' is not"},
    {"[gait]\nsegment = 5 x 2\n", "t.ini:2: [gait] segment: '5 x 2': omegas must be numbers"},
    {"[gait]\nsegment = 5 5 2\nsegment = 9 5 2\n", "t.ini:3: [gait] segment: servo rate"},
    {"[gait]\nsegment = 5 5 2\nomega1 = 5\n",
     "t.ini:3: [gait] omega1: give either omega1/omega2/cycles or segment lines"},
    {"[sim]\nrtol = 0\n", "t.ini:2: [sim] rtol: 0 is out of range"},
    {"[sim]\nform = both\n", "t.ini:2: [sim] form: 'both' is not dimensional or nondimensional"},
    {"[sim]\nstep = 1\n", "t.ini:2: [sim] step: unknown key (known: integrator, rtol, atol, sample_dt, form, max_steps, max_output_mb)"},
    {"[sim]\nmax_steps = 0\n", "t.ini:2: [sim] max_steps: '0' is not a whole number"},
    {"[initial]\nheading_deg = nan\n", "t.ini:2: [initial] heading_deg: 'nan' is not a finite decimal number"},
    {"[initial]\nz = 1\n", "t.ini:2: [initial] z: unknown key"},
    {"[map]\npoints = 3\n", "t.ini:2: [map] points: '3' is not a whole number in 4..201"},
    {"[map]\nh0_points = 40\n", "t.ini:2: [map] h0_points: '40' is not a whole number in 4..33"},
    {"[map]\nmethod = secant\n", "t.ini:2: [map] method: 'secant' is not broyden, newton or forward"},
    {"[map]\nintegrator = euler\n", "t.ini:2: [map] integrator: 'euler' is not rk8pd or dopri5"},
    {"[sim]\nintegrator = RK8PD\n", "t.ini:2: [sim] integrator: 'RK8PD' is not rk8pd or dopri5"},
    {"[map]\nomega_min = 3\nomega_max = 2\n", "t.ini:3: [map] omega_max: omega_min 3 must be below omega_max 2"},
    {"[map]\nomega_min = 9\n", "t.ini:2: [map] omega_min: omega_min 9 must be below omega_max 7.38"},
    {"[map]\nresidual = 0\n", "t.ini:2: [map] residual: 0 is out of range"},
    {"[waypoints]\nwp = 1\n", "t.ini:2: [waypoints] wp: '1' is not 'x y'"},
    {"[waypoints]\nwp = 1 nan\n", "t.ini:2: [waypoints] wp: '1 nan' is not 'x y'"},
    {"[waypoints]\nwp = 1 2 3\n", "t.ini:2: [waypoints] wp: '1 2 3' is not 'x y'"},
    {"[waypoints]\nwp = 0 0\n", "t.ini:2: [waypoints] wp: waypoint 1 is on the start point"},
    {"[waypoints]\nwp = 0 1\nwp = 0 1\n", "t.ini:3: [waypoints] wp: waypoint 2 is on the waypoint before it"},
    {"[waypoints]\nacceptance_radius = -1\n", "t.ini:2: [waypoints] acceptance_radius: -1 is out of range"},
    {"[waypoints]\nradius = 1\n", "t.ini:2: [waypoints] radius: unknown key"},
    {"[controller]\nkind = lqr\n", "t.ini:2: [controller] kind: 'lqr' is not open, pid, mpc, table or firmware"},
    {"[controller]\nkp = 1\nhorizen = 3\n", "t.ini:3: [controller] horizen: unknown key (did you mean horizon?) (known: table, firmware, kind, link_corruption, reference_hz, kp, ki, kd, algorithm, horizon,"},
    {"[estimator]\nmemory_cycles = 0\n", "t.ini:2: [estimator] memory_cycles: 0 is out of range"},
    {"[estimator]\nmemory = 3\n", "t.ini:2: [estimator] memory: unknown key (known: enabled, heading_sigma_deg,"},
    {"[controller]\nlink_corruption = 0.6\n", "t.ini:2: [controller] link_corruption: 0.6 is out of range"},
    {"[controller]\nreference_hz = 0\n", "t.ini:2: [controller] reference_hz: 0 is out of range"},
    {"[controller]\nfirmware =\n", "t.ini:2: [controller] firmware:"},
    {"[controller]\nalgorithm = LD_FOO\n", "t.ini:2: [controller] algorithm: 'LD_FOO' is not an NLopt algorithm"},
    {"[controller]\nalgorithm = LD_AUGLAG\n", "t.ini:2: [controller] algorithm: 'LD_AUGLAG' needs a subsidiary optimizer"},
    {"[controller]\nhorizon = 0\n", "t.ini:2: [controller] horizon: '0' is not a whole number in 1..20"},
    {"[controller]\nweight_cross = -1\n", "t.ini:2: [controller] weight_cross: -1 is out of range"},
    {"[controller]\nkp = inf\n", "t.ini:2: [controller] kp: 'inf' is not a finite decimal number"},
    {"[plant]\nlift_coeff = -1\n", "t.ini:2: [plant] lift_coeff: -1 is out of range"},
    {"[plant]\ncolour = red\n", "t.ini:2: [plant] colour: unknown key"},
    {"[disturbance]\ncurrent_x = 20\n", "t.ini:2: [disturbance] current_x: 20 is out of range"},
    {"[disturbance]\nheading_noise_deg = -1\n", "t.ini:2: [disturbance] heading_noise_deg: -1 is out of range"},
    {"[disturbance]\nseed = -3\n", "t.ini:2: [disturbance] seed: '-3' is not a whole number"},
    {"[disturbance]\nwind = 1\n", "t.ini:2: [disturbance] wind: unknown key"},
    {"[run]\nmax_time = 0\n", "t.ini:2: [run] max_time: 0 is out of range"},
    {"[plan]\nstep = swim 3\n", "t.ini:2: [plan] step: 'swim' is not forward, turn or out_and_back"},
    {"[plan]\nstep = forward\n", "t.ini:2: [plan] step: 'forward' is not a primitive (forward, turn or out_and_back) and its argument"},
    /* one rule for every number a user writes: no hex in a step either */
    {"[plan]\nstep = forward 0x10\n", "t.ini:2: [plan] step: 'forward 0x10': forward takes N (cycles, 1..100000)"},
    {"[plan]\nstep = turn 0x5a\n", "t.ini:2: [plan] step: 'turn 0x5a': turn takes DEG"},
    {"[plan]\nstep = forward 2.5\n", "t.ini:2: [plan] step: 'forward 2.5': forward takes N"},
    {"[plan]\nstep = out_and_back 0\n", "t.ini:2: [plan] step: 'out_and_back 0': out_and_back takes N"},
    {"[plan]\nstep = forward 2\n[waypoints]\nwp = 0 1\n", "t.ini:2: [plan] step: give [waypoints] or [plan], not both"},
    {"[plan]\ntolerance_deg = 0\n", "t.ini:2: [plan] tolerance_deg: 0 is out of range"},
    {"[faults]\nlink_cut_at = -1\n", "t.ini:2: [faults] link_cut_at: '-1' is not 'T [DURATION]'"},
    {"[faults]\nlink_cut_at = 3 0\n", "t.ini:2: [faults] link_cut_at: '3 0' is not 'T [DURATION]'"},
    {"[faults]\nlink_cut_at = 3 1 2\n", "t.ini:2: [faults] link_cut_at: '3 1 2' is not"},
    {"[faults]\nlink_burst_at = 3\n", "t.ini:2: [faults] link_burst_at: '3' is not 'T DURATION'"},
    {"[faults]\nlink_cut = sideways\n", "t.ini:2: [faults] link_cut: 'sideways' is not both, to_board or to_host"},
    {"[faults]\nservo_stuck_at = nan\n", "t.ini:2: [faults] servo_stuck_at: 'nan' is not a finite decimal number"},
    {"[faults]\nboard_reset_at = -2\n", "t.ini:2: [faults] board_reset_at: -2 is out of range"},
    {"[faults]\nmeteor_at = 3\n", "t.ini:2: [faults] meteor_at: unknown key (known: link_cut_at, link_burst_at, link_cut, board_reset_at,"},
};

static void bad_input_names_file_line_and_key(void **state)
{
    (void)state;
    static swim_scenario sc;
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        swim_error err = {{0}};
        swim_status st = load(bad_cases[i].text, NULL, 0, &sc, &err);
        if (st == SWIM_OK)
            fail_msg("accepted: %s", bad_cases[i].text);
        if (strncmp(err.msg, bad_cases[i].message, strlen(bad_cases[i].message)) != 0)
            fail_msg("case %zu: got '%s', want '%s...'", i, err.msg,
                     bad_cases[i].message);
        assert_null(strchr(err.msg, '\n')); /* one line */
    }
}

static void overlong_line_is_refused(void **state)
{
    (void)state;
    static swim_scenario sc;
    char text[2000];
    strcpy(text, "[robot]\n; ");
    memset(text + 10, 'x', 1500);
    strcpy(text + 1510, "\nmass = 1\n");
    swim_error err;
    assert_int_equal(load(text, NULL, 0, &sc, &err), SWIM_ERR_INVALID);
    assert_string_equal(err.msg, "t.ini:2: line longer than 510 characters");
}

static void indented_keys_are_keys(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    assert_int_equal(load("[robot]\n  mass = 2\n\tradius = 0.1\n", NULL, 0, &sc, &err),
                     SWIM_OK);
    assert_near(sc.robot.mass, 2, 0);
    assert_near(sc.robot.radius, 0.1, 0);
}

/* A long path keeps the line number (the name is cut from the left); a
 * path given in the file is the file's, one on the command line the
 * command's; a key given many times is found at its second line fast. */
static void paths_and_places(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    char name[900];
    memset(name, 'd', sizeof name);
    memcpy(name + sizeof name - 12, "/scene.ini", 11);
    swim_ini ini;
    swim_ini_init(&ini);
    assert_int_equal(swim_ini_read_string(&ini, name, "[robot]\nmass = -1\n", &err), SWIM_OK);
    assert_int_equal(swim_scenario_from_ini(&ini, &sc, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "/scene.ini:2: [robot] mass: -1 is out of range"));
    assert_true(strncmp(err.msg, "...", 3) == 0);
    swim_ini_free(&ini);

    swim_ini_init(&ini);
    assert_int_equal(swim_ini_read_string(&ini, "lab/tank/run.ini",
                                          "[controller]\ntable = tables/t.h\n", &err), SWIM_OK);
    assert_int_equal(swim_scenario_from_ini(&ini, &sc, &err), SWIM_OK);
    assert_string_equal(sc.table_path, "lab/tank/tables/t.h");
    assert_int_equal(swim_ini_override(&ini, "controller.table=here.h",
                                       swim_scenario_key_repeatable, &err), SWIM_OK);
    assert_int_equal(swim_scenario_from_ini(&ini, &sc, &err), SWIM_OK);
    assert_string_equal(sc.table_path, "here.h");
    swim_ini_free(&ini);
    assert_int_equal(load("[controller]\ntable = /abs/t.h\n", NULL, 0, &sc, &err), SWIM_OK);
    assert_string_equal(sc.table_path, "/abs/t.h");

    /* 60000 distinct keys and one repeated: the repeat found at its line */
    size_t n = 60000, size = n * 16 + 64, len = 0;
    char *text = malloc(size);
    assert_non_null(text);
    len += (size_t)snprintf(text + len, size - len, "[robot]\nmass = 1\n");
    for (size_t i = 0; i < n; i++)
        len += (size_t)snprintf(text + len, size - len, "k%zu = 1\n", i);
    snprintf(text + len, size - len, "mass = 2\n");
    assert_int_equal(load(text, NULL, 0, &sc, &err), SWIM_ERR_INVALID);
    char want[80];
    snprintf(want, sizeof want, "t.ini:%zu: [robot] mass: duplicate key (first given at t.ini:2)",
             n + 3);
    assert_string_equal(err.msg, want);
    free(text);
}

static void overrides_replace_and_name_themselves(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    const char *text = "[robot]\nmass = 2\n[gait]\nsegment = 5 5 3\nsegment = 4 4 2\n";
    const char *ov1[] = {"robot.mass=3", "gait.segment = 6 3 1", "gait.segment=5 5 1"};
    assert_int_equal(load(text, ov1, 3, &sc, &err), SWIM_OK);
    assert_near(sc.robot.mass, 3, 0);
    assert_int_equal(sc.gait.n_segments, 2);
    assert_near(sc.gait.segment[0].omega1, 6, 0);
    assert_near(sc.gait.segment[1].omega1, 5, 0);

    const char *ov2[] = {"robot.mass=-3"};
    assert_int_equal(load(text, ov2, 1, &sc, &err), SWIM_ERR_INVALID);
    assert_string_equal(err.msg,
                        "-s robot.mass: [robot] mass: -3 is out of range: need > 0 "
                        "and <= 10000 kg (total mass m)");
    const char *ov3[] = {"robot.colour=red"};
    assert_int_equal(load(text, ov3, 1, &sc, &err), SWIM_ERR_INVALID);
    assert_true(strncmp(err.msg, "-s robot.colour: [robot] colour: unknown key", 44) == 0);
    const char *ov4[] = {"robotmass=1"};
    assert_int_equal(load(text, ov4, 1, &sc, &err), SWIM_ERR_INVALID);
    assert_string_equal(err.msg, "-s: 'robotmass=1' is not of the form section.key=value");
    /* an override may also fix what the file gets wrong */
    const char *ov5[] = {"robot.mass=1"};
    assert_int_equal(load("[robot]\nmass = -2\n", ov5, 1, &sc, &err), SWIM_OK);
}

static void closed_loop_sections(void **state)
{
    (void)state;
    static swim_scenario sc;
    swim_error err;
    const char *text = "[waypoints]\nwp = 0 1\nwp = -1 1\nlookahead = 0.4\n"
                       "[controller]\nkind = pid\nalgorithm = LN_BOBYQA\nhorizon = 4\nkd = 0.3\n"
                       "[estimator]\nmemory_cycles = 50\n"
                       "[plant]\nlift_coeff = 1.44\nflap_length = 0.1\n"
                       "[disturbance]\ncurrent_x = 0.01\nheading_noise_deg = 2\n"
                       "[run]\nmax_time = 50\n";
    assert_int_equal(load(text, NULL, 0, &sc, &err), SWIM_OK);
    assert_int_equal(sc.waypoints.n, 2);
    assert_near(sc.waypoints.point[1].x, -1, 0);
    assert_near(sc.waypoints.settings.lookahead, 0.4, 0);
    assert_ptr_equal(sc.controller, &swim_ctrl_pid);
    assert_string_equal(sc.kind->name, "pid");
    assert_string_equal(sc.kind->plant, "model");
    /* every kind's keys are kept, whichever kind swims: each in its kind */
    const swim_ctrl_mpc_settings *m = swim_scenario_mpc(&sc);
    assert_int_equal(m->mpc.algorithm, NLOPT_LN_BOBYQA);
    assert_int_equal(m->mpc.horizon, 4);
    assert_near(m->estimator.memory_cycles, 50, 0);
    const swim_pid_gains *g = swim_scenario_ctrl_settings(&sc, &swim_ctrl_pid);
    assert_near(g->kd, 0.3, 0);
    assert_near(g->kp, 0.7, 0);
    /* [faults]: a cut for good or for a while, a burst, a way */
    const char *faults = "[faults]\nlink_cut_at = 12\nlink_burst_at = 3 0.5\nlink_cut = to_host\n"
                         "sensor_stuck_at = 40\n";
    assert_int_equal(load(faults, NULL, 0, &sc, &err), SWIM_OK);
    assert_near(sc.faults.link_cut_at, 12, 0);
    assert_true(isinf(sc.faults.link_cut_for));
    assert_near(sc.faults.link_burst_for, 0.5, 0);
    assert_int_equal(sc.faults.link_cut, SWIM_CUT_TO_HOST);
    assert_near(sc.faults.sensor_stuck_at, 40, 0);
    assert_true(sc.faults.servo_stuck_at < 0); /* never */
    const char *cut2[] = {"faults.link_cut_at=12 2.5"};
    assert_int_equal(load(faults, cut2, 1, &sc, &err), SWIM_OK);
    assert_near(sc.faults.link_cut_for, 2.5, 0);
    assert_true(swim_faults_during(13, 12, 2.5) && !swim_faults_during(14.5, 12, 2.5));
    /* firmware: the board decides, no controller of the host's */
    const char *fw[] = {"controller.kind=firmware"};
    assert_int_equal(load(text, fw, 1, &sc, &err), SWIM_OK);
    assert_null(sc.controller);
    assert_string_equal(sc.kind->plant, "board");
    assert_int_equal(load(text, NULL, 0, &sc, &err), SWIM_OK);
    /* the plant differs only where [plant] says; its flap arm follows */
    assert_near(sc.plant.lift_coeff, 1.44, 0);
    assert_near(sc.robot.lift_coeff, 1.2, 0);
    assert_near(sc.plant.flap_arm, 0.05, 1e-15);
    assert_near(sc.robot.flap_arm, 0.045, 1e-15);
    assert_near(sc.plant.mass, sc.robot.mass, 0);
    assert_near(sc.sim.current_x, 0.01, 0);
    assert_near(sc.sensor.heading_noise, 2 * DEG, 1e-15);
    assert_near(sc.run.max_time, 50, 0);
    /* waypoint overrides replace the file's list */
    const char *ov[] = {"waypoints.wp=3 3"};
    assert_int_equal(load(text, ov, 1, &sc, &err), SWIM_OK);
    assert_int_equal(sc.waypoints.n, 1);
}

static void number_parsing_is_strict(void **state)
{
    (void)state;
    double v;
    long n;
    assert_true(swim_parse_double(" 1.5e-3 ", &v) && v == 1.5e-3);
    assert_false(swim_parse_double("1.5.3", &v));
    assert_false(swim_parse_double("-inf", &v));
    assert_false(swim_parse_double("NaN", &v));
    assert_false(swim_parse_double("", &v));
    assert_true(swim_parse_int("12", 1, 20, &n) && n == 12);
    assert_false(swim_parse_int("21", 1, 20, &n));
    assert_false(swim_parse_int("99999999999999999999", 1, 20, &n));
    assert_false(swim_parse_int("3x", 1, 20, &n));
    /* one rule for reals and whole numbers: decimal only */
    assert_false(swim_parse_double("0x1p3", &v));
    assert_false(swim_parse_int("0x10", 0, 100, &n));
    assert_false(swim_parse_double("1e", &v));
    assert_false(swim_parse_double(".", &v));
    assert_true(swim_parse_double(".5", &v) && v == 0.5);
    assert_true(swim_parse_double("-5.", &v) && v == -5.0);
    /* too small for a double is a small number; too large is none */
    assert_true(swim_parse_double("1e-310", &v) && v > 0 && v < 1e-300);
    assert_true(swim_parse_double("1e-400", &v) && v == 0);
    assert_false(swim_parse_double("1e400", &v));
}

/* Numbers written in the fewest digits that read back as the same double
 * (a whole part written out), over the values a file holds and over a
 * spread of others, each read back by the strict reader. */
static void numbers_are_written_in_their_shortest_exact_form(void **state)
{
    (void)state;
    char b[32];
    assert_string_equal(swim_format_double(0.044, b, sizeof b), "0.044");
    assert_string_equal(swim_format_double(1000, b, sizeof b), "1000");
    assert_string_equal(swim_format_double(20, b, sizeof b), "20");
    assert_string_equal(swim_format_double(-0.7421, b, sizeof b), "-0.7421");
    assert_string_equal(swim_format_double(0.1 + 0.2, b, sizeof b), "0.30000000000000004");
    assert_string_equal(swim_format_double(1e-20, b, sizeof b), "1e-20");
    assert_string_equal(swim_format_double(123456.5, b, sizeof b), "123456.5");
    assert_string_equal(swim_format_double(0, b, sizeof b), "0");
    double x = 0.37;
    for (int i = 0; i < 2000; i++) {
        x = 3.9 * x * (1 - x); /* a spread of doubles with every digit used */
        double vals[3] = {x, x * 1e-7, (x - 0.5) * 1e9};
        for (int k = 0; k < 3; k++) {
            double back;
            swim_format_double(vals[k], b, sizeof b);
            if (!swim_parse_double(b, &back) || back != vals[k])
                fail_msg("%.17g written as %s", vals[k], b);
        }
    }
}

/* The one name-table helper, on a table of structs and on a
 * NULL-terminated table of pointers to them. */
typedef struct {
    const char *name;
    int value;
} named_int;
static const named_int named[] = {{"one", 1}, {"two", 2}, {"three", 3}};
static const named_int *const named_ptrs[] = {&named[2], &named[0], NULL};

static void name_tables_find_list_and_parse(void **state)
{
    (void)state;
    const swim_names a = SWIM_NAMES(named), b = SWIM_NAMES_OF_POINTERS(named_ptrs);
    assert_int_equal(a.count, 3);
    assert_int_equal(b.count, 2);
    const named_int *e = swim_names_find(&a, "two");
    assert_ptr_equal(e, &named[1]);
    assert_int_equal(swim_names_index(&a, "three"), 2);
    assert_int_equal(swim_names_index(&a, "Two"), -1); /* exact, case included */
    assert_ptr_equal(swim_names_find(&b, "one"), &named[0]);
    assert_int_equal(swim_names_index(&b, "one"), 1);
    assert_null(swim_names_find(&b, "two")); /* in the array, not in the table */
    assert_int_equal(swim_names_index_of(&b, &named[2]), 0);
    assert_int_equal(swim_names_index_of(&b, &named[1]), -1);
    char buf[64], why[100];
    swim_names_list(&a, buf, sizeof buf);
    assert_string_equal(buf, "one, two or three");
    swim_names_list(&b, buf, sizeof buf);
    assert_string_equal(buf, "three or one");
    assert_null(swim_names_parse(&b, "four", why, sizeof why));
    assert_string_equal(why, "'four' is not three or one");
    assert_ptr_equal(swim_names_parse(&a, "one", why, sizeof why), &named[0]);
    assert_null(swim_names_parse(&a, "tow", why, sizeof why));
    assert_string_equal(why, "'tow' is not one, two or three (did you mean two?)");
}

/* A typo's likely word: an insertion, a deletion, a substitution and two
 * neighbours swapped count one each; within a third of the word's length
 * (at least 1, at most 3); the nearest, the first of equals; "or" of a
 * list is no word; too far, none. */
static void a_typo_names_the_word_it_likely_was(void **state)
{
    (void)state;
    const char *keys = "wp, acceptance_radius, lookahead, integral_gain";
    char w[64];
    assert_true(swim_nearest_word("aceptance_radius", keys, w, sizeof w));
    assert_string_equal(w, "acceptance_radius");
    assert_true(swim_nearest_word("lookahaed", keys, w, sizeof w)); /* a swap */
    assert_string_equal(w, "lookahead");
    assert_true(swim_nearest_word("pmc", "open, pid, mpc, table or firmware", w, sizeof w));
    assert_string_equal(w, "mpc");
    assert_true(swim_nearest_word("integral_gian_x", keys, w, sizeof w)); /* 3 of 15 */
    assert_string_equal(w, "integral_gain");
    assert_false(swim_nearest_word("integral_gainxxxx", keys, w, sizeof w)); /* 4: over 3 */
    assert_false(swim_nearest_word("frobnicate", keys, w, sizeof w));
    assert_string_equal(w, "");
    assert_false(swim_nearest_word("rk5", "rk8pd or dopri5", w, sizeof w)); /* 3 of 3 */
    assert_false(swim_nearest_word("ox", "a or b", w, sizeof w)); /* "or" is no word */
    assert_true(swim_nearest_word("tw", "to, two", w, sizeof w)); /* the first of equals */
    assert_string_equal(w, "to");
    char hint[80];
    swim_did_you_mean("mas", "mass, radius", hint, sizeof hint);
    assert_string_equal(hint, " (did you mean mass?)");
    swim_did_you_mean("zzz", "mass, radius", hint, sizeof hint);
    assert_string_equal(hint, "");
}

/* The key reference against the reader: every key it lists with a
 * default is a key the reader takes, its default a value the reader
 * accepts and stores unchanged (the reference is made from the same key
 * tables; this is the other path, the one a user's file takes). */
static void the_key_reference_is_what_the_reader_reads(void **state)
{
    (void)state;
    enum { MAX = 600 };
    swim_key_doc *docs = malloc(sizeof *docs * MAX);
    assert_non_null(docs);
    int n = swim_scenario_key_docs(NULL, docs, MAX);
    assert_true(n > 100 && n < MAX);
    swim_scenario *sc = malloc(sizeof *sc), *plain = malloc(sizeof *plain);
    assert_non_null(sc);
    assert_non_null(plain);
    const char *base = "[waypoints]\nwp = 0 1\n";
    swim_error err;
    assert_int_equal(load(base, NULL, 0, plain, &err), SWIM_OK);
    int tried = 0;
    for (int i = 0; i < n; i++) {
        const swim_key_doc *d = &docs[i];
        assert_true(swim_scenario_section_known(d->section));
        assert_non_null(d->meaning);
        if (!d->fallback[0] || strcmp(d->fallback, "as [robot]") == 0 ||
            strcmp(d->fallback, "auto") == 0 || strcmp(d->fallback, "none") == 0)
            continue;
        char ov[300];
        snprintf(ov, sizeof ov, "%s.%s=%s", d->section, d->key, d->fallback);
        const char *ovs[1] = {ov};
        swim_status st = load(base, ovs, 1, sc, &err);
        if (st != SWIM_OK)
            fail_msg("%s: %s", ov, err.msg);
        tried++;
    }
    assert_true(tried > 100);
    /* a key the reference does not list is one the reader refuses */
    const char *ovs[1] = {"disturbance.current_z=1"};
    assert_int_equal(load(base, ovs, 1, sc, &err), SWIM_ERR_INVALID);
    for (int i = 0; i < n; i++)
        assert_false(strcmp(docs[i].section, "disturbance") == 0 &&
                     strcmp(docs[i].key, "current_z") == 0);
    /* one section alone */
    int m = swim_scenario_key_docs("disturbance", docs, MAX);
    assert_true(m >= 11);
    for (int i = 0; i < m; i++)
        assert_string_equal(docs[i].section, "disturbance");
    free(docs);
    free(sc);
    free(plain);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(values_arrive_in_si_units),
        cmocka_unit_test(empty_file_is_the_paper_preset),
        cmocka_unit_test(bad_input_names_file_line_and_key),
        cmocka_unit_test(overlong_line_is_refused),
        cmocka_unit_test(indented_keys_are_keys),
        cmocka_unit_test(overrides_replace_and_name_themselves),
        cmocka_unit_test(paths_and_places),
        cmocka_unit_test(closed_loop_sections),
        cmocka_unit_test(number_parsing_is_strict),
        cmocka_unit_test(numbers_are_written_in_their_shortest_exact_form),
        cmocka_unit_test(name_tables_find_list_and_parse),
        cmocka_unit_test(a_typo_names_the_word_it_likely_was),
        cmocka_unit_test(the_key_reference_is_what_the_reader_reads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
