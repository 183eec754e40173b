/* A fleet's one tracker, its lines handed on by id (swim_tracker_demux.h). */
#include "swim_tracker_demux.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "swim_pose_feed.h"

struct swim_tracker_demux {
    int sock;
    int n;
    char ids[SWIM_DEMUX_MAX][SWIM_DEMUX_ID_MAX];
    int write_fd[SWIM_DEMUX_MAX], read_fd[SWIM_DEMUX_MAX];
    pthread_t thread;
    int started;
    atomic_int stop;
    pthread_mutex_t lock;   /* the figures */
    swim_demux_stats stats;
};

/* One line: its id's robot gets the rest, with its newline. */
static void hand_on(swim_tracker_demux *d, const char *line)
{
    while (*line == ' ' || *line == '\t')
        line++;
    if (!*line || *line == '#' || *line == '\r')
        return;
    const char *comma = strchr(line, ',');
    size_t len = comma ? (size_t)(comma - line) : 0;
    int k = -1;
    for (int i = 0; comma && i < d->n && k < 0; i++)
        if (strlen(d->ids[i]) == len && strncmp(d->ids[i], line, len) == 0)
            k = i;
    pthread_mutex_lock(&d->lock);
    d->stats.lines++;
    if (k < 0) {
        if (!d->stats.unknown++)
            snprintf(d->stats.first_unknown, sizeof d->stats.first_unknown, "%.80s", line);
        pthread_mutex_unlock(&d->lock);
        return;
    }
    d->stats.per_robot[k]++;
    pthread_mutex_unlock(&d->lock);
    char out[512];
    int m = snprintf(out, sizeof out, "%s\n", comma + 1);
    if (m <= 0 || (size_t)m >= sizeof out || write(d->write_fd[k], out, (size_t)m) != m) {
        pthread_mutex_lock(&d->lock);
        d->stats.dropped++;
        pthread_mutex_unlock(&d->lock);
    }
}

static void *serve(void *arg)
{
    swim_tracker_demux *d = arg;
    char buf[4096];
    while (!d->stop) {
        struct pollfd p = {d->sock, POLLIN, 0};
        if (poll(&p, 1, 50) <= 0)
            continue;
        ssize_t n = recv(d->sock, buf, sizeof buf - 1, 0);
        if (n <= 0)
            continue;
        buf[n] = '\0';
        for (char *line = buf, *next; line && *line; line = next) {
            next = strchr(line, '\n');
            if (next)
                *next++ = '\0';
            hand_on(d, line);
        }
    }
    return NULL;
}

swim_status swim_tracker_demux_open(const swim_tracker_settings *source,
                                    const char (*ids)[SWIM_DEMUX_ID_MAX], int n,
                                    swim_tracker_settings *out, swim_tracker_demux **demux,
                                    char *why, size_t size)
{
    *demux = NULL;
    if (source->kind != SWIM_SOURCE_UDP) {
        snprintf(why, size, "[tracker] source: a fleet's tracker is udp://HOST:PORT (one for "
                 "every robot, each line its robot's id first)");
        return SWIM_ERR_INVALID;
    }
    if (n < 1 || n > SWIM_DEMUX_MAX) {
        snprintf(why, size, "a fleet of %d robots: 1 to %d", n, SWIM_DEMUX_MAX);
        return SWIM_ERR_INVALID;
    }
    swim_tracker_demux *d = calloc(1, sizeof *d);
    if (!d)
        return SWIM_ERR_NOMEM;
    d->n = n;
    d->sock = -1;
    pthread_mutex_init(&d->lock, NULL);
    for (int k = 0; k < n; k++)
        d->write_fd[k] = d->read_fd[k] = -1;
    swim_status st = swim_tracker_listen(source, &d->sock, why, size);
    if (st != SWIM_OK) {
        swim_tracker_demux_close(d);
        return st;
    }
    for (int k = 0; k < n; k++) {
        int p[2] = {-1, -1};
        int ok = pipe(p) == 0;
        d->read_fd[k] = p[0];
        d->write_fd[k] = p[1]; /* closed with the rest on a failure below */
        if (!ok || fcntl(p[0], F_SETFD, FD_CLOEXEC) != 0 ||
            fcntl(p[1], F_SETFD, FD_CLOEXEC) != 0 || fcntl(p[0], F_SETFL, O_NONBLOCK) != 0 ||
            fcntl(p[1], F_SETFL, O_NONBLOCK) != 0) {
            snprintf(why, size, "a pipe for robot %d's poses: %s", k + 1, strerror(errno));
            swim_tracker_demux_close(d);
            return SWIM_ERR_IO;
        }
        snprintf(d->ids[k], sizeof d->ids[k], "%s", ids[k]);
        out[k] = *source;
        out[k].kind = SWIM_SOURCE_FD;
        out[k].fd = p[0];
        snprintf(out[k].path, sizeof out[k].path, "udp://%s:%d id %s", source->host,
                 source->port, ids[k]);
    }
    if (pthread_create(&d->thread, NULL, serve, d) != 0) {
        snprintf(why, size, "the tracker's thread: %s", strerror(errno));
        swim_tracker_demux_close(d);
        return SWIM_ERR_IO;
    }
    d->started = 1;
    *demux = d;
    return SWIM_OK;
}

void swim_tracker_demux_close(swim_tracker_demux *d)
{
    if (!d)
        return;
    if (d->started) {
        d->stop = 1;
        pthread_join(d->thread, NULL);
    }
    if (d->sock >= 0)
        close(d->sock);
    for (int k = 0; k < d->n; k++) {
        if (d->write_fd[k] >= 0)
            close(d->write_fd[k]);
        if (d->read_fd[k] >= 0)
            close(d->read_fd[k]);
    }
    pthread_mutex_destroy(&d->lock);
    free(d);
}

void swim_tracker_demux_stats(swim_tracker_demux *d, swim_demux_stats *out)
{
    pthread_mutex_lock(&d->lock);
    *out = d->stats;
    pthread_mutex_unlock(&d->lock);
}
