/* A live robot's parts: the tracker's line format, its poses onto the
 * tank's frame and the drive's clock (a replayed file, UDP on 127.0.0.1,
 * the tracker's own clock), what the drive asks of them (a position at a
 * boundary, a cycle's mean heading across +-180 deg), the serial port on a
 * pseudo-terminal, and the host's end of the link on scripted bytes. */
#define _XOPEN_SOURCE 700 /* posix_openpt */
#include "support.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "swim_host_link.h"
#include "swim_identity.h"
#include "swim_pose_feed.h"
#include "swim_serial.h"
#include "swim_tracker_demux.h"

static void the_line_format_is_datas(void **state)
{
    (void)state;
    double v[5];
    int n = 0;
    assert_int_equal(swim_pose_line_parse("1.5,0.25,-3", v, &n), 1);
    assert_int_equal(n, 3);
    assert_near(v[0], 1.5, 0);
    assert_near(v[2], -3, 0);
    assert_int_equal(swim_pose_line_parse("2, 1e-3 ,4,3.14\r\n", v, &n), 1);
    assert_int_equal(n, 4);
    assert_near(v[3], 3.14, 0);
    assert_int_equal(swim_pose_line_parse("2,1,4,3.14,-0.5", v, &n), 1); /* and phi */
    assert_int_equal(n, 5);
    assert_near(v[4], -0.5, 0);
    assert_int_equal(swim_pose_line_parse("t,x,y,theta", v, &n), 0);
    assert_int_equal(swim_pose_line_parse("# a comment", v, &n), 0);
    assert_int_equal(swim_pose_line_parse("", v, &n), 0);
    const char *bad[] = {"1,2", "1,2,3,4,5,6", "1,2,x", "nan,1,2", "1,2,inf", "1;2;3", "1,2,3 4",
                         "1,,3", "time,x,y", "1e999,0,0", "0x10,0,0", "1,2,3,"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        assert_int_equal(swim_pose_line_parse(bad[i], v, &n), -1);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

/* A track in mm, its frame turned 90 deg and moved to (1, 2): replayed on
 * its own times, each pose where the tank's frame has it. */
static void a_replay_lands_on_the_tanks_frame(void **state)
{
    (void)state;
    char path[] = "/tmp/swim-test-trackXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    write_file(path, "t,x,y,theta\n# moved\n0,0,0,0\n0.5,100,0,0.1\n1.0,100,200,0.2\n");
    swim_tracker_settings s;
    swim_tracker_settings_default(&s);
    char why[300];
    assert_int_equal(swim_tracker_source_parse(path, &s, why, sizeof why), 1);
    s.units = SWIM_UNITS_MM;
    s.origin_x = 1;
    s.origin_y = 2;
    s.rotation = M_PI / 2;
    swim_clock clock;
    swim_clock_start(&clock, 1);
    swim_pose_feed *f;
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_OK);
    assert_int_equal(swim_pose_feed_fd(f), -1);
    assert_near(swim_pose_feed_due(f), 0, 0);
    assert_int_equal(swim_pose_feed_take(f, 0.7), 0); /* two due */
    const swim_pose_sample *p = swim_pose_feed_last(f);
    assert_non_null(p);
    assert_near(p->t, 0.5, 1e-12);
    assert_near(p->x, 1, 1e-12); /* (0.1 m, 0) turned 90 deg: (0, 0.1) */
    assert_near(p->y, 2.1, 1e-12);
    assert_near(p->theta, 0.1 + M_PI / 2, 1e-12);
    assert_near(swim_pose_feed_due(f), 1.0, 1e-12);
    assert_int_equal(swim_pose_feed_take(f, 5), 1); /* the last, and the end */
    double x, y;
    assert_int_equal(swim_pose_feed_position(f, 0.75, 0, &x, &y), 1);
    assert_near(x, 1 - 0.1, 1e-12); /* half way from (1, 2.1) to (0.8, 2.1) */
    assert_near(y, 2.1, 1e-12);
    assert_int_equal(swim_pose_feed_position(f, 1.2, 0.1, &x, &y), 0); /* beyond reach */
    assert_int_equal(swim_pose_feed_position(f, 1.05, 0.1, &x, &y), 1); /* moved on */
    assert_near(x, 0.8 - 0.2 * 0.1, 1e-12);
    assert_int_equal(swim_pose_feed_position(f, -1, 1, &x, &y), 0);
    swim_pose_stats st;
    swim_pose_feed_stats(f, &st);
    assert_int_equal(st.poses, 3);
    assert_near(st.rate_hz, 2, 1e-9);
    assert_int_equal(st.age_known, 0);
    swim_pose_feed_close(f);
    /* a replay with a line that is not a pose is refused at its line */
    write_file(path, "0,0,0\n0.1,zero,0\n");
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_ERR_INVALID);
    assert_non_null(strstr(why, ":2: not a pose"));
    write_file(path, "0,0,0\n0,1,0\n");
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "not after"));
    unlink(path);
}

/* How fast the poses say the robot moves: the speed over the last half
 * second (a robot at 0.05 m/s, noise of 5 mm, and a marker that jumps
 * 0.3 m), the turn rate over the last 0.1 s (a rocking of 3 deg at
 * 1 Hz, and the same in degrees read as radians). */
/* The track written at path, replayed on a clock started now. */
static swim_pose_feed *replay_feed(const char *path, swim_clock *clock)
{
    swim_tracker_settings s;
    swim_tracker_settings_default(&s);
    char why[300];
    assert_int_equal(swim_tracker_source_parse(path, &s, why, sizeof why), 1);
    swim_clock_start(clock, 1);
    swim_pose_feed *f;
    assert_int_equal(swim_pose_feed_open(&s, clock, NULL, &f, why, sizeof why), SWIM_OK);
    return f;
}

static void the_poses_say_how_fast_it_moves(void **state)
{
    (void)state;
    char path[] = "/tmp/swim-test-motionXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *out = fdopen(fd, "w");
    for (int k = 0; k <= 90; k++) { /* 3 s at 30 Hz */
        double t = k / 30.0, wobble = 0.005 * (k % 2 ? 1 : -1);
        double th = 3 * DEG * sin(2 * M_PI * t);
        fprintf(out, "%.6f,%.6f,%.6f,%.9f\n", t, 0.05 * t + wobble, 0.0, k < 60 ? th : th / DEG);
    }
    fprintf(out, "3.0333,0.45,0,0\n"); /* the marker jumps */
    fclose(out);
    swim_clock clock;
    swim_pose_feed *f = replay_feed(path, &clock);
    double speed, turn;
    swim_pose_feed_take(f, 1.0);
    assert_int_equal(swim_pose_feed_motion(f, 0.5, 0.1, &speed, &turn), 1);
    assert_true(speed > 0.03 && speed < 0.07);   /* 0.05, and the noise's 10 mm / 0.5 s at most */
    assert_true(turn < 2 * M_PI * 3 * DEG * 1.1); /* the rocking's peak rate, 0.33 rad/s */
    swim_pose_feed_take(f, 2.95);
    swim_pose_feed_motion(f, 0.5, 0.1, &speed, &turn);
    assert_true(turn > 5); /* degrees as radians: tens of rad/s */
    swim_pose_feed_take(f, 3.04);
    swim_pose_feed_motion(f, 0.5, 0.1, &speed, &turn);
    assert_true(speed > 0.5); /* 0.3 m in half a second */
    swim_pose_feed_close(f);
    unlink(path);
}

/* A robot drifting at 2 cm/s under 3 mm of noise: the rest pose (the
 * mean) lags half the second behind it, the drifting one (a line's end)
 * is where it is now, within the noise. */
static void a_drifting_robot_is_where_it_is_now(void **state)
{
    (void)state;
    char path[] = "/tmp/swim-test-driftXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *out = fdopen(fd, "w");
    for (int k = 0; k <= 60; k++) { /* 2 s at 30 Hz */
        double t = k / 30.0, n = 0.003 * ((k * 7919) % 13 - 6) / 6.0;
        fprintf(out, "%.6f,%.6f,%.6f,0\n", t, 0.5 + 0.02 * t + n, 1.0 - n);
    }
    fclose(out);
    swim_clock clock;
    swim_pose_feed *f = replay_feed(path, &clock);
    swim_pose_feed_take(f, 3.0);
    swim_pose_sample rest, now;
    swim_pose_feed_rest(f, 1.0, &rest);
    swim_pose_feed_drifting(f, 1.0, &now);
    assert_near(rest.x, 0.5 + 0.02 * 1.5, 0.002);   /* half a second behind */
    assert_near(now.x, 0.5 + 0.02 * 2.0, 0.002);    /* where it is */
    assert_near(now.y, 1.0, 0.002);
    swim_pose_feed_close(f);
    unlink(path);
}

/* A cycle's mean heading from a theta that crosses +-180 deg: the mean of
 * the unwrapped angle, wrapped once. */
static void the_mean_heading_crosses_180(void **state)
{
    (void)state;
    char path[] = "/tmp/swim-test-trackXXXXXX";
    int fd = mkstemp(path);
    close(fd);
    FILE *out = fopen(path, "w");
    for (int k = 0; k <= 100; k++) { /* from 170 to 190 deg over 1 s */
        double th = (170 + 20 * k / 100.0) * DEG;
        fprintf(out, "%.3f,0,0,%.9f\n", k * 0.01, th > M_PI ? th - 2 * M_PI : th);
    }
    fclose(out);
    swim_tracker_settings s;
    swim_tracker_settings_default(&s);
    char why[300];
    swim_tracker_source_parse(path, &s, why, sizeof why);
    swim_clock clock;
    swim_clock_start(&clock, 1);
    swim_pose_feed *f;
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_OK);
    swim_pose_feed_take(f, 10);
    double mean;
    assert_int_equal(swim_pose_feed_mean_heading(f, 0, 1, &mean), 1);
    assert_near(mean, -M_PI, 1e-6); /* 180 deg */
    assert_int_equal(swim_pose_feed_mean_heading(f, 0.25, 0.75, &mean), 1);
    assert_near(fabs(mean), M_PI, 1e-6);
    assert_int_equal(swim_pose_feed_mean_heading(f, 0, 0.5, &mean), 1);
    assert_near(mean, 175 * DEG, 1e-6);
    assert_int_equal(swim_pose_feed_mean_heading(f, 5, 6, &mean), 0); /* nothing seen there */
    swim_pose_feed_close(f);
    unlink(path);
}

/* A port on 127.0.0.1 nobody holds (the kernel's pick, let go). */
static int free_port(void)
{
    int s = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(s, (struct sockaddr *)&a, sizeof a), 0);
    socklen_t n = sizeof a;
    getsockname(s, (struct sockaddr *)&a, &n);
    close(s);
    return ntohs(a.sin_port);
}

static void send_to(int port, const char *text)
{
    int s = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_true(sendto(s, text, strlen(text), 0, (struct sockaddr *)&a, sizeof a) ==
                (ssize_t)strlen(text));
    close(s);
}

/* A fleet's one tracker on 127.0.0.1: each line to its robot's feed by
 * the id it starts with (ids a and b), a line of no robot's id counted and
 * kept, and the port refused to a second listener. */
static void one_tracker_serves_a_fleet_by_id(void **state)
{
    (void)state;
    swim_tracker_settings s, each[2];
    swim_tracker_settings_default(&s);
    char src[64], why[300];
    int port = free_port();
    snprintf(src, sizeof src, "udp://127.0.0.1:%d", port);
    assert_int_equal(swim_tracker_source_parse(src, &s, why, sizeof why), 1);
    const char ids[2][SWIM_DEMUX_ID_MAX] = {"a", "b"};
    swim_tracker_demux *d;
    assert_int_equal(swim_tracker_demux_open(&s, ids, 2, each, &d, why, sizeof why), SWIM_OK);
    swim_tracker_demux *again;
    assert_int_equal(swim_tracker_demux_open(&s, ids, 2, each, &again, why, sizeof why),
                     SWIM_ERR_INVALID);
    s.clock = SWIM_CLOCK_TRACKER;
    each[0].clock = each[1].clock = SWIM_CLOCK_TRACKER;
    swim_clock clock;
    swim_clock_start(&clock, 1);
    swim_pose_feed *fa, *fb;
    assert_int_equal(swim_pose_feed_open(&each[0], &clock, NULL, &fa, why, sizeof why), SWIM_OK);
    assert_int_equal(swim_pose_feed_open(&each[1], &clock, NULL, &fb, why, sizeof why), SWIM_OK);
    send_to(port, "a,1.0,0.1,0.2\nb,1.0,0.7,0.8\nc,1.0,9,9");
    send_to(port, "b,1.1,0.71,0.81");
    for (int k = 0; k < 100; k++) { /* bounded: 5 s */
        swim_pose_feed_take(fa, swim_clock_now(&clock));
        swim_pose_feed_take(fb, swim_clock_now(&clock));
        swim_pose_stats sb;
        swim_pose_feed_stats(fb, &sb);
        if (swim_pose_feed_last(fa) && sb.poses == 2)
            break;
        poll(NULL, 0, 50);
    }
    assert_non_null(swim_pose_feed_last(fa));
    assert_near(swim_pose_feed_last(fa)->x, 0.1, 1e-12);
    assert_near(swim_pose_feed_last(fb)->x, 0.71, 1e-12);
    swim_pose_stats sa;
    swim_pose_feed_stats(fa, &sa);
    assert_int_equal(sa.poses, 1);
    swim_demux_stats ds;
    swim_tracker_demux_stats(d, &ds);
    assert_int_equal(ds.lines, 4);
    assert_int_equal(ds.unknown, 1);
    assert_string_equal(ds.first_unknown, "c,1.0,9,9");
    swim_pose_feed_close(fa);
    swim_pose_feed_close(fb);
    swim_tracker_demux_close(d);
}

/* Datagrams on 127.0.0.1 stamped with Unix time: their ages are their
 * latencies (a pose captured 0.2 s ago is 0.2 s old), lines that are not
 * poses are counted, and a datagram may hold two lines. */
static void udp_poses_carry_their_age(void **state)
{
    (void)state;
    swim_tracker_settings s;
    swim_tracker_settings_default(&s);
    char src[64], why[300], text[200];
    int port = free_port();
    snprintf(src, sizeof src, "udp://127.0.0.1:%d", port);
    assert_int_equal(swim_tracker_source_parse(src, &s, why, sizeof why), 1);
    swim_clock clock;
    swim_clock_start(&clock, 1);
    swim_pose_feed *f;
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_OK);
    double now = swim_clock_unix_now();
    snprintf(text, sizeof text, "%.6f,0.1,0.2,0.3\n%.6f,0.2,0.2,0.3", now - 0.3, now - 0.2);
    send_to(port, text);
    send_to(port, "hello");
    struct pollfd p = {swim_pose_feed_fd(f), POLLIN, 0};
    for (int k = 0; k < 50 && swim_pose_feed_last(f) == NULL; k++) { /* bounded: 5 s */
        poll(&p, 1, 100);
        swim_pose_feed_take(f, swim_clock_now(&clock));
    }
    for (int k = 0; k < 10; k++) {
        poll(&p, 1, 20);
        swim_pose_feed_take(f, swim_clock_now(&clock));
    }
    swim_pose_stats st;
    swim_pose_feed_stats(f, &st);
    assert_int_equal(st.poses, 2);
    assert_int_equal(st.bad_lines, 1);
    assert_string_equal(st.first_bad, "hello");
    assert_int_equal(st.age_known, 1);
    assert_true(st.age_max >= 0.3 - 1e-3 && st.age_max < 0.3 + 0.5);
    assert_true(st.age_p50 >= 0.2 - 2e-3);
    const swim_pose_sample *last = swim_pose_feed_last(f);
    assert_near(last->t, swim_clock_of_unix(&clock, now - 0.2), 1e-5);
    swim_pose_feed_close(f);
    /* with the tracker's own clock the freshest pose sets it: ages above it */
    s.clock = SWIM_CLOCK_TRACKER;
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_OK);
    send_to(port, "100.0,0,0\n100.5,0,0");
    p.fd = swim_pose_feed_fd(f);
    for (int k = 0; k < 50 && swim_pose_feed_last(f) == NULL; k++) {
        poll(&p, 1, 100);
        swim_pose_feed_take(f, swim_clock_now(&clock));
    }
    swim_pose_feed_take(f, swim_clock_now(&clock));
    swim_pose_feed_stats(f, &st);
    assert_int_equal(st.poses, 2);
    assert_int_equal(st.age_known, 0);
    last = swim_pose_feed_last(f);
    assert_near(last->t - last->arrived, 0, 1e-9); /* the freshest is taken as fresh */
    double x, y; /* and the one before it, 0.5 s older */
    assert_int_equal(swim_pose_feed_position(f, last->t - 0.5, 0, &x, &y), 1);
    swim_pose_feed_close(f);
    /* the address taken: refused with why */
    int holder = socket(AF_INET, SOCK_DGRAM, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(holder, (struct sockaddr *)&a, sizeof a), 0);
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "cannot listen there: Address already in use (another swim "
                                "drive"));
    close(holder);
}

/* Datagrams that arrive out of order (a radio, a busy bridge): the pose
 * older than the last is counted and dropped, so the robot is never
 * placed back where it was. */
static void backward_poses_are_dropped(void **state)
{
    (void)state;
    swim_tracker_settings s;
    swim_tracker_settings_default(&s);
    char src[64], why[300];
    int port = free_port();
    snprintf(src, sizeof src, "udp://127.0.0.1:%d", port);
    assert_int_equal(swim_tracker_source_parse(src, &s, why, sizeof why), 1);
    s.clock = SWIM_CLOCK_TRACKER;
    swim_clock clock;
    swim_clock_start(&clock, 1);
    swim_pose_feed *f;
    assert_int_equal(swim_pose_feed_open(&s, &clock, NULL, &f, why, sizeof why), SWIM_OK);
    send_to(port, "10.0,0.10,0.5");
    send_to(port, "10.2,0.30,0.5");
    send_to(port, "10.1,0.20,0.5"); /* overtaken on the way */
    send_to(port, "10.3,0.40,0.5");
    struct pollfd p = {swim_pose_feed_fd(f), POLLIN, 0};
    swim_pose_stats st = {0};
    for (int k = 0; k < 50 && st.poses + st.out_of_order < 4; k++) { /* bounded: 5 s */
        poll(&p, 1, 100);
        swim_pose_feed_take(f, swim_clock_now(&clock));
        swim_pose_feed_stats(f, &st);
    }
    assert_int_equal(st.poses, 3);
    assert_int_equal(st.out_of_order, 1);
    double x, y;
    const swim_pose_sample *last = swim_pose_feed_last(f);
    assert_near(last->x, 0.40, 1e-12);
    /* between the poses kept: the line from 0.30 to 0.40, not back to 0.20 */
    assert_int_equal(swim_pose_feed_position(f, last->t - 0.05, 0, &x, &y), 1);
    assert_near(x, 0.35, 1e-9);
    swim_pose_feed_close(f);
}

/* The serial port on a pseudo-terminal: termios (libserialport cannot
 * open one), raw bytes both ways, and the other end's close seen. */
static void a_pseudo_terminal_is_a_serial_port(void **state)
{
    (void)state;
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    assert_true(m >= 0);
    assert_int_equal(grantpt(m), 0);
    assert_int_equal(unlockpt(m), 0);
    char slave[100];
    snprintf(slave, sizeof slave, "%s", ptsname(m));
    swim_serial *s;
    char why[300];
    assert_int_equal(swim_serial_open(slave, 57600, &s, why, sizeof why), SWIM_OK);
    assert_string_equal(swim_serial_backend(s), "termios");
    assert_non_null(strstr(swim_serial_why(s), "pseudo-terminal"));
    const uint8_t out[] = {0xA5, 0x0A, 0x0D, 0x00, 0xFF, 0x11, 0x13};
    assert_int_equal(swim_serial_write(s, out, sizeof out, 1000), SWIM_OK);
    uint8_t got[16];
    ssize_t n = 0;
    for (int k = 0; k < 50 && n < (ssize_t)sizeof out; k++) {
        struct pollfd p = {m, POLLIN, 0};
        poll(&p, 1, 100);
        ssize_t r = read(m, got + n, sizeof got - (size_t)n);
        n += r > 0 ? r : 0;
    }
    assert_int_equal(n, sizeof out); /* raw: no CR/LF translation, no XON/XOFF */
    assert_memory_equal(got, out, sizeof out);
    assert_int_equal(write(m, out, sizeof out), (ssize_t)sizeof out);
    long r = 0;
    for (int k = 0; k < 50 && r < (long)sizeof out; k++) {
        struct pollfd p = {swim_serial_fd(s), POLLIN, 0};
        poll(&p, 1, 100);
        long q = swim_serial_read(s, got + r, sizeof got - (size_t)r);
        assert_true(q >= 0);
        r += q;
    }
    assert_int_equal(r, sizeof out);
    assert_memory_equal(got, out, sizeof out);
    assert_int_equal(swim_serial_read(s, got, sizeof got), 0); /* nothing more */
    close(m);
    assert_int_equal(swim_serial_read(s, got, sizeof got), -1); /* the other end gone */
    swim_serial_close(s);
    assert_int_equal(swim_serial_open("/tmp/swim-no-such-port", 57600, &s, why, sizeof why),
                     SWIM_ERR_IO);
    assert_non_null(strstr(why, "No such file"));
    assert_int_equal(swim_serial_open("/dev/null", 57600, &s, why, sizeof why), SWIM_ERR_IO);
    assert_non_null(strstr(why, "not a serial port"));
}

/* ---- the host's end of the link, on scripted bytes ----------------------- */

typedef struct {
    uint8_t sent[512];
    size_t n_sent;
    int hellos, restarts, cycles, fails, warns, lost;
    swim_stop_reason reason;
    char text[400];
} script;

static void s_write(void *u, const uint8_t *b, size_t n)
{
    script *s = u;
    memcpy(s->sent + s->n_sent, b, n);
    s->n_sent += n;
}
static void s_hello(void *u, const swim_link_hello *h)
{
    (void)h;
    ((script *)u)->hellos++;
}
static void s_restarted(void *u)
{
    ((script *)u)->restarts++;
}
static void s_cycle(void *u, const swim_link_cycle *c)
{
    (void)c;
    ((script *)u)->cycles++;
}
static void s_fail(void *u, swim_stop_reason r, const char *t)
{
    script *s = u;
    s->fails++;
    s->reason = r;
    snprintf(s->text, sizeof s->text, "%s", t);
}
static void s_warn(void *u, const char *t)
{
    script *s = u;
    s->warns++;
    snprintf(s->text, sizeof s->text, "%s", t);
}
static void s_event(void *u, swim_plant_event_kind k)
{
    ((script *)u)->lost += k == SWIM_EVENT_FRAME_LOST;
}

/* The board's frame of a type and seq into the session at t. */
static void board_says(swim_host_link *l, double t, uint8_t type, uint8_t seq,
                       const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, seq, len, {0}};
    memcpy(f.payload, payload, len);
    uint8_t b[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, b);
    for (uint8_t i = 0; i < n; i++)
        swim_host_link_receive(l, t, b[i]);
}

static uint8_t hello_of(uint64_t id, uint8_t cause, uint8_t flags, uint8_t *p)
{
    swim_link_hello h = {SWIM_LINK_VERSION, cause, 50, flags, 1500, 2000, 950, 2050, 2000, {0}, 5,
                         5461};
    swim_identity_to_bytes(id, h.identity);
    return swim_link_pack_hello(&h, p);
}

/* A board that says HELLO, reports, loses a frame, restarts by its
 * watchdog (and begins its seq again), and a board made for another robot;
 * a quiet link is asked for a HELLO and then named lost. */
static void the_host_link_makes_sense_of_a_board(void **state)
{
    (void)state;
    script sc = {0};
    swim_host_link_hooks h = {s_write, s_hello, s_restarted, s_cycle, s_fail, s_warn, s_event,
                              NULL, &sc};
    swim_host_link_settings set;
    swim_host_link_settings_default(&set);
    uint64_t id = swim_identity_make(0x11223344u, 0x55667788u);
    set.identity = id;
    set.check_robot = 1;
    swim_host_link l;
    swim_host_link_init(&l, &set, &h, 0);
    swim_host_link_watch(&l, 0.4, 1);
    assert_int_equal(sc.n_sent, 0);
    swim_host_link_watch(&l, 0.6, 1); /* no HELLO after ask_after: asked */
    assert_true(sc.n_sent > 0);
    assert_int_equal(sc.sent[1], SWIM_LINK_HELLO);
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    uint8_t n = hello_of(swim_identity_make(0x11223344u, 0x99999999u), SWIM_LINK_RESET_POWER,
                         SWIM_LINK_HELLO_ANSWER, p);
    board_says(&l, 0.2, SWIM_LINK_HELLO, 0, p, n); /* its table differs: not asked */
    assert_int_equal(sc.fails, 0);
    swim_link_cycle c = {1, 0, -10, 10, 16384, 16384, 3, 0, 0, 0, 0, SWIM_LINK_MODE_GAIT,
                         0, 0, 16384, 16384};
    n = swim_link_pack_cycle(&c, p);
    board_says(&l, 1.0, SWIM_LINK_CYCLE, 1, p, n);
    c.cycle = 3;
    n = swim_link_pack_cycle(&c, p);
    board_says(&l, 3.0, SWIM_LINK_CYCLE, 3, p, n); /* seq 2 lost on the way */
    assert_int_equal(sc.cycles, 2);
    assert_int_equal(l.frames_lost, 1);
    assert_int_equal(sc.lost, 1);
    n = hello_of(id, SWIM_LINK_RESET_WATCHDOG, 0, p);
    board_says(&l, 4.0, SWIM_LINK_HELLO, 0, p, n);
    assert_int_equal(sc.restarts, 1);
    assert_non_null(strstr(sc.text, "restarted at t = 4.00 s (the watchdog)"));
    c.cycle = 1;
    n = swim_link_pack_cycle(&c, p);
    board_says(&l, 5.0, SWIM_LINK_CYCLE, 1, p, n); /* its seq again from 0: not a repeat */
    assert_int_equal(sc.cycles, 3);
    assert_int_equal(l.frames_lost, 1);
    assert_int_equal(swim_host_link_board_accepted(&l), 3 + 3);
    uint8_t ack[2] = {SWIM_LINK_STOP, 7};
    board_says(&l, 5.5, SWIM_LINK_ACK, 2, ack, 2);
    assert_int_equal(l.stop_acked, 1);
    assert_near(l.stop_acked_at, 5.5, 0);
    size_t before = sc.n_sent;
    swim_host_link_watch(&l, 6.1, 1); /* quiet for 0.6 s: asked */
    assert_true(sc.n_sent > before);
    swim_host_link_watch(&l, 8.45, 0);
    assert_int_equal(sc.fails, 0);
    swim_host_link_watch(&l, 8.5001, 0); /* 3 s without a byte */
    assert_int_equal(sc.fails, 1);
    assert_int_equal(sc.reason, SWIM_STOP_LINK_LOST);
    /* another robot's board */
    script other = {0};
    h.user = &other;
    swim_host_link_init(&l, &set, &h, 0);
    n = hello_of(swim_identity_make(0xdeadbeefu, 0x55667788u), SWIM_LINK_RESET_EXTERNAL, 0, p);
    board_says(&l, 0.5, SWIM_LINK_HELLO, 0, p, n);
    assert_int_equal(other.fails, 1);
    assert_non_null(strstr(other.text, "made for robot deadbeef, table 55667788; the scenario's "
                                       "is robot 11223344"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_line_format_is_datas),
        cmocka_unit_test(a_replay_lands_on_the_tanks_frame),
        cmocka_unit_test(the_mean_heading_crosses_180),
        cmocka_unit_test(the_poses_say_how_fast_it_moves),
        cmocka_unit_test(a_drifting_robot_is_where_it_is_now),
        cmocka_unit_test(one_tracker_serves_a_fleet_by_id),
        cmocka_unit_test(udp_poses_carry_their_age),
        cmocka_unit_test(backward_poses_are_dropped),
        cmocka_unit_test(a_pseudo_terminal_is_a_serial_port),
        cmocka_unit_test(the_host_link_makes_sense_of_a_board),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
