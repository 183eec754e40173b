/* Campaign files: a shard written and read back is the same; forged ones,
 * their checksum made right, are refused at the line and for the reason
 * that is wrong. */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "swim_campaign_file.h"
#include "swim_checked.h"

static char path[64];

static swim_campaign_id an_id(void)
{
    swim_campaign_id id = {"lab/square tank.ini", "0123456789abcdef", "0.5.0 (commit test)",
                           4, 9, 2, 2};
    return id;
}

static swim_campaign_row a_row(int variant, int kind)
{
    swim_campaign_row r = {variant, kind, 77, 1, SWIM_STOP_COMPLETED, 5, 5,
                           12.5, 0.02, 80.25, 69.1, 39.6, kind == 0 ? 0.003 : NAN};
    return r;
}

static swim_status read_back(swim_campaign_id *id, swim_campaign_row **rows, long *count,
                             swim_error *err)
{
    long cap = 0;
    *rows = NULL;
    *count = 0;
    return swim_campaign_file_read(path, id, rows, count, &cap, err);
}

static void a_shard_round_trips(void **state)
{
    (void)state;
    swim_campaign_id id = an_id(), got;
    swim_campaign_row rows[8];
    for (int i = 0; i < 8; i++)
        rows[i] = a_row(1 + 2 * (i / 4), i % 4);
    rows[5].completed = 0;
    rows[5].stop = SWIM_STOP_NO_PROGRESS;
    rows[5].waypoints_reached = 2;
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    swim_campaign_file_write(f, &id, rows, 8);
    fclose(f);
    swim_campaign_row *back;
    long n;
    swim_error err;
    assert_int_equal(read_back(&got, &back, &n, &err), SWIM_OK);
    assert_int_equal(n, 8);
    assert_string_equal(got.scenario, id.scenario); /* a blank in the path */
    assert_string_equal(got.config, id.config);
    assert_string_equal(got.version, id.version);
    assert_int_equal(got.variants, 4);
    assert_int_equal(got.shard_k, 2);
    assert_int_equal(got.shard_m, 2);
    for (int i = 0; i < 8; i++) {
        assert_int_equal(back[i].variant, rows[i].variant);
        assert_int_equal(back[i].kind, rows[i].kind);
        assert_int_equal(back[i].stop, rows[i].stop);
        assert_int_equal(back[i].waypoints_reached, rows[i].waypoints_reached);
        assert_near(back[i].time_s, rows[i].time_s, 1e-9);
    }
    free(back);
}

/* A file whose checksum is right around this text. */
static void forge(const char *header, const char *row)
{
    char text[2048];
    snprintf(text, sizeof text,
             "# swimctl campaign, format 4\n%s%s\n%s\n", header,
             SWIM_CAMPAIGN_COLUMNS, row);
    swim_error err;
    assert_int_equal(swim_checked_write(path, text, strlen(text), &err), SWIM_OK);
}

#define GOOD_HEADER                                                                         \
    "# campaign.scenario = s.ini\n# campaign.config = 0123456789abcdef\n"                 \
    "# campaign.version = v\n# campaign.variants = 4\n# campaign.seed = 9\n"              \
    "# campaign.shard = 2/2\n"
#define GOOD_ROW "1,mpc,77,1,completed,5,5,12.5,0.02,80.25,69.1,39.6,"

static void forged_shards_are_refused(void **state)
{
    (void)state;
    struct {
        const char *header, *row, *message;
    } cases[] = {
        {GOOD_HEADER, "1,mpc,77,1,completed,-5,99,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: a field is not what a campaign writes"},
        {GOOD_HEADER, "1,mpc,77,1,completed,6,5,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: the figures contradict"},
        {GOOD_HEADER, "1,mpc,77,0,completed,5,5,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: the figures contradict"},
        {GOOD_HEADER, "1,lqr,77,1,completed,5,5,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: a field is not"},
        {GOOD_HEADER, "1,mpc,77,1,completed,5,5,0x1p3,0.02,80.25,69.1,39.6,",
         ":9: malformed row: a field is not"},
        {GOOD_HEADER, "1,mpc,77,1,completed,5,5,12.5,0.02,80.25,69.1",
         ":9: malformed row: a row needs 13 fields"},
        {GOOD_HEADER, "5,mpc,77,1,completed,5,5,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: variant 5 of a campaign of 4"},
        {GOOD_HEADER, "2,mpc,77,1,completed,5,5,12.5,0.02,80.25,69.1,39.6,",
         ":9: malformed row: variant 2 is not of shard 2/2"},
        {"# campaign.scenario = s.ini\n# campaign.config = 0123456789abcdef\n"
         "# campaign.version = v\n# campaign.variants = 0\n# campaign.seed = 9\n"
         "# campaign.shard = 2/2\n", GOOD_ROW, "campaign.variants '0' is not a whole number"},
        {"# campaign.scenario = s.ini\n# campaign.config = 0123456789abcdef\n"
         "# campaign.version = v\n# campaign.variants = 4611686018427387904\n"
         "# campaign.seed = 9\n# campaign.shard = 2/2\n", GOOD_ROW,
         "campaign.variants '4611686018427387904' is not"},
        {"# campaign.scenario = s.ini\n# campaign.config = 0123456789abcdef\n"
         "# campaign.version = v\n# campaign.variants = 4\n# campaign.seed = 9\n"
         "# campaign.seed = 8\n# campaign.shard = 2/2\n", GOOD_ROW,
         ":7: campaign.seed given twice (first at line 6)"},
        {"# campaign.scenario = s.ini\n# campaign.config = xyz\n"
         "# campaign.version = v\n# campaign.variants = 4\n# campaign.seed = 9\n"
         "# campaign.shard = 2/2\n", GOOD_ROW, "scenario, config or version is malformed"},
        {"# campaign.scenario = s.ini\n# campaign.config = 0123456789abcdef\n"
         "# campaign.version = v\n# campaign.variants = 4\n# campaign.seed = 9\n"
         "# campaign.shard = 3/2\n", GOOD_ROW, "campaign.shard '3/2' is not K/M"},
        {"# campaign.scenario = s.ini\n# campaign.version = v\n# campaign.variants = 4\n"
         "# campaign.seed = 9\n# campaign.shard = 2/2\n", GOOD_ROW, "the header has no campaign.config"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        forge(cases[i].header, cases[i].row);
        swim_campaign_id id;
        swim_campaign_row *rows;
        long n;
        swim_error err;
        swim_status st = read_back(&id, &rows, &n, &err);
        free(rows);
        if (st == SWIM_OK)
            fail_msg("case %zu accepted", i);
        if (!strstr(err.msg, cases[i].message))
            fail_msg("case %zu: '%s' lacks '%s'", i, err.msg, cases[i].message);
        assert_null(strchr(err.msg, '\n'));
    }
}

/* The fingerprint covers the scenario's text and every override. */
static void the_config_sees_text_and_overrides(void **state)
{
    (void)state;
    char a[17], b[17], c[17], d[17];
    swim_error err;
    FILE *f = fopen(path, "w");
    fputs("[robot]\nmass = 1\n", f);
    fclose(f);
    const char *ov[] = {"robot.mass=2"};
    assert_int_equal(swim_campaign_config(path, NULL, 0, 1, a, &err), SWIM_OK);
    assert_int_equal(swim_campaign_config(path, ov, 1, 1, b, &err), SWIM_OK);
    assert_int_equal(swim_campaign_config(path, NULL, 0, 2, c, &err), SWIM_OK);
    f = fopen(path, "w");
    fputs("[robot]\nmass = 1.1\n", f);
    fclose(f);
    assert_int_equal(swim_campaign_config(path, NULL, 0, 1, d, &err), SWIM_OK);
    assert_string_not_equal(a, b);
    assert_string_not_equal(a, c);
    assert_string_not_equal(a, d);
    assert_int_equal(swim_campaign_config("/no/such/file.ini", NULL, 0, 1, d, &err), SWIM_ERR_IO);
}

static int setup(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/swim_campaign_test_%d.csv", (int)getpid());
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(path);
    return 0;
}

/* The variants' water: over 400 of them, steady in about a quarter,
 * a step in about 30 % (at 10 to 60 s, to at most 30 % of the top
 * speed), a gradient in a quarter (at most 0.02 1/s), a gust in 30 %; the
 * same index draws the same water. */
static void variants_draw_water_that_changes(void **state)
{
    (void)state;
    const double top = 0.06;
    int steady = 0, step = 0, gradient = 0, gust = 0, capped = 0;
    for (int i = 0; i < 400; i++) {
        swim_variant v, again;
        swim_variant_draw(9, i, (swim_point){0, 0}, top, &v);
        swim_variant_draw(9, i, (swim_point){0, 0}, top, &again);
        assert_true(memcmp(&v.water, &again.water, sizeof v.water) == 0);
        const swim_water *w = &v.water;
        int g = 0;
        for (int j = 0; j < 4; j++) {
            g |= w->gradient[j] != 0;
            assert_true(fabs(w->gradient[j]) <= 0.02);
        }
        steady += !swim_water_varies(w);
        step += w->n_changes > 0;
        gradient += g;
        gust += w->gust_sigma > 0;
        if (w->n_changes) {
            assert_int_equal(w->n_changes, 1);
            assert_true(w->change[0].t >= 10 && w->change[0].t <= 60);
            assert_true(hypot(w->change[0].vx, w->change[0].vy) <= 0.3 * top + 1e-12);
        }
        if (w->gust_sigma > 0)
            assert_true(w->gust_sigma <= 0.1 * top && w->gust_tau >= 3 && w->gust_tau <= 15);
        /* the local current, with the gradient, within 30 % of the top
         * speed everywhere near the course (sampled along its legs) */
        double worst = 0;
        for (int j = 0; g && j < v.n_wp; j++) {
            swim_point a = j ? v.wp[j - 1] : (swim_point){0, 0}, b = v.wp[j];
            for (int k = 0; k <= 20; k++)
                for (int side = 0; side < 9; side++) {
                    double px = a.x + (b.x - a.x) * k / 20 + 0.25 * (side % 3 - 1),
                           py = a.y + (b.y - a.y) * k / 20 + 0.25 * (side / 3 - 1);
                    worst = fmax(worst, hypot(v.current_x + w->gradient[0] * px + w->gradient[1] * py,
                                              v.current_y + w->gradient[2] * px + w->gradient[3] * py));
                }
        }
        assert_true(worst <= 0.3 * top + 1e-12);
        capped += worst > 0.3 * top - 1e-6;
        assert_true(w->seed == v.seed);
    }
    assert_true(steady > 70 && steady < 130);
    assert_true(step > 90 && step < 150);
    assert_true(gradient > 70 && gradient < 130);
    assert_true(gust > 90 && gust < 150);
    assert_true(capped > 10); /* the cap is met, not only missed */
}

/* The campaign's plot: one lost variant does not set the axis (it is
 * drawn on the edge and counted), and a failed one is a cross. */
static void the_plot_clips_outliers_and_marks_failures(void **state)
{
    (void)state;
    swim_campaign_row rows[60];
    for (int i = 0; i < 60; i++) {
        int kind = i % 3, v = i / 3;
        rows[i] = (swim_campaign_row){.variant = v, .kind = kind, .completed = 1,
                                      .stop = SWIM_STOP_COMPLETED, .waypoints_reached = 4,
                                      .waypoints_total = 4, .crosstrack_rms_m = 0.02 + 0.001 * v,
                                      .time_s = 80 + v, .nominal_time_s = 70};
    }
    rows[0].crosstrack_rms_m = 0.510; /* mpc's variant 0 lost its way */
    rows[4].completed = 0;            /* pid's variant 1 gave up */
    rows[4].stop = SWIM_STOP_NO_PROGRESS;
    char *text = NULL;
    size_t size = 0;
    FILE *f = open_memstream(&text, &size);
    assert_non_null(f);
    assert_int_equal(swim_campaign_plot(f, rows, 60, "t"), SWIM_OK);
    fclose(f);
    assert_non_null(strstr(text, ">1 above, up to 510<"));
    assert_non_null(strstr(text, "(1 cross-track, 0 time)"));
    assert_non_null(strstr(text, ">a variant not completed (1)<"));
    /* the axis ends near the rest: no tick label of 100 mm or more */
    assert_null(strstr(text, ">100<"));
    assert_null(strstr(text, ">500<"));
    int crosses = 0;
    for (const char *p = text; (p = strstr(p, "stroke=\"#c8322d\" stroke-width=\"2.5\"")); p++)
        crosses++;
    assert_int_equal(crosses, 2); /* the failed variant and the legend's */
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_shard_round_trips),
        cmocka_unit_test(forged_shards_are_refused),
        cmocka_unit_test(the_config_sees_text_and_overrides),
        cmocka_unit_test(variants_draw_water_that_changes),
        cmocka_unit_test(the_plot_clips_outliers_and_marks_failures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
