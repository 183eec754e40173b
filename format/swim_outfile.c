/* Output files written to a temporary and renamed when complete; devices,
 * FIFOs and standard output written in place; live temporaries removed on
 * a signal or at exit. */
#define _GNU_SOURCE /* fopencookie */
#include "swim_outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The temporaries that exist now, for the signal handler: plain arrays,
 * written with the signals blocked, read by the handler. */
#define LIVE_MAX 600 /* a fleet of 128 robots: four outputs each, and the fleet's own */
static char live_path[LIVE_MAX][SWIM_OUTFILE_PATH + 16];
static volatile sig_atomic_t live_used[LIVE_MAX];

static void remove_live(void)
{
    for (int i = 0; i < LIVE_MAX; i++)
        if (live_used[i]) {
            unlink(live_path[i]);
            live_used[i] = 0;
        }
}

static void on_signal(int sig)
{
    remove_live();
    signal(sig, SIG_DFL);
    raise(sig);
}

static const int fatal_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

void swim_outfile_guard(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaddset(&sa.sa_mask, fatal_signals[i]);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaction(fatal_signals[i], &sa, NULL);
    signal(SIGXFSZ, SIG_IGN); /* past ulimit -f, write fails with EFBIG */
    atexit(remove_live);
}

static void block_signals(sigset_t *old)
{
    sigset_t s;
    sigemptyset(&s);
    for (size_t i = 0; i < sizeof fatal_signals / sizeof fatal_signals[0]; i++)
        sigaddset(&s, fatal_signals[i]);
    sigprocmask(SIG_BLOCK, &s, old);
}

static void forget(swim_outfile *of)
{
    if (of->slot > 0) {
        sigset_t old;
        block_signals(&old);
        live_used[of->slot - 1] = 0;
        sigprocmask(SIG_SETMASK, &old, NULL);
        of->slot = 0;
    }
}

/* mkstemp and registration with the signals blocked, so that no signal
 * can come between the two. */
static int make_temporary(swim_outfile *of)
{
    sigset_t old;
    block_signals(&old);
    int fd = mkstemp(of->tmp);
    if (fd >= 0) {
        for (int i = 0; i < LIVE_MAX; i++)
            if (!live_used[i]) {
                memcpy(live_path[i], of->tmp, sizeof live_path[i]);
                live_used[i] = 1;
                of->slot = i + 1;
                break;
            }
        if (of->slot == 0) { /* more live outputs than any command has */
            close(fd);
            unlink(of->tmp);
            fd = -1;
            errno = EMFILE;
        }
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    return fd;
}

/* The stream's writes go through write_fd, which keeps the reason of the
 * first failure (stdio's error flag does not say why, and errno is long
 * gone by the time the caller looks). */
typedef struct {
    int fd;
    int *error;
} sink_fd;

static ssize_t write_fd(void *cookie, const char *buf, size_t size)
{
    sink_fd *s = cookie;
    size_t done = 0;
    while (done < size) {
        ssize_t n = write(s->fd, buf + done, size - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            if (!*s->error)
                *s->error = n < 0 ? errno : EIO;
            return done ? (ssize_t)done : -1;
        }
        done += (size_t)n;
    }
    return (ssize_t)done;
}

static int close_fd(void *cookie)
{
    sink_fd *s = cookie;
    int rc = close(s->fd);
    if (rc != 0 && !*s->error)
        *s->error = errno;
    free(s);
    return rc;
}

/* A stream on fd whose failures land in *error; closes fd on failure. */
static FILE *stream_on(int fd, int *error)
{
    sink_fd *s = malloc(sizeof *s);
    FILE *f = NULL;
    if (s) {
        *s = (sink_fd){fd, error};
        f = fopencookie(s, "w", (cookie_io_functions_t){NULL, write_fd, NULL, close_fd});
    }
    if (!f) {
        free(s);
        close(fd);
    }
    return f;
}

static mode_t new_file_mode(void)
{
    mode_t mask = umask(0);
    umask(mask);
    return 0666 & ~mask;
}

/* The process began with descriptor 1 closed (swim_outfile_guard_stdio). */
static int stdout_closed;

void swim_outfile_guard_stdio(void)
{
    for (int fd = 0; fd <= 2; fd++)
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
            /* held by /dev/null, so that no file opened later takes it */
            int held = open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
            if (held >= 0 && held != fd) {
                dup2(held, fd);
                close(held);
            }
            if (fd == 1)
                stdout_closed = 1;
        }
}

static swim_status open_in_place(swim_outfile *of, const char *path, swim_error *err)
{
    of->in_place = 1;
    if (strcmp(path, "-") == 0) {
        snprintf(of->path, sizeof of->path, "standard output");
        if (stdout_closed) {
            swim_error_set(err, "standard output", NULL, NULL,
                           "is closed: give the output a file with -o");
            return SWIM_ERR_IO;
        }
        of->f = stdout;
        return SWIM_OK;
    }
    int fd = open(path, O_WRONLY | O_TRUNC | O_CLOEXEC);
    of->f = fd >= 0 ? stream_on(fd, &of->error) : NULL;
    if (!of->f) {
        swim_error_set(err, path, NULL, NULL, "cannot open: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

swim_status swim_outfile_open(swim_outfile *of, const char *path, swim_error *err)
{
    memset(of, 0, sizeof *of);
    if (!*path) {
        swim_error_set(err, "''", NULL, NULL, "an empty path is no output");
        return SWIM_ERR_IO;
    }
    if (strlen(path) >= sizeof of->path) {
        swim_error_set(err, path, NULL, NULL, "path too long");
        return SWIM_ERR_IO;
    }
    snprintf(of->path, sizeof of->path, "%s", path);
    struct stat st;
    int exists = stat(path, &st) == 0;
    if (!exists && errno != ENOENT) {
        swim_error_set(err, path, NULL, NULL, "cannot create: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    if (strcmp(path, "-") == 0 || (exists && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode)))
        return open_in_place(of, path, err);
    if (exists && S_ISDIR(st.st_mode)) {
        swim_error_set(err, path, NULL, NULL, "cannot write: it is a directory");
        return SWIM_ERR_IO;
    }
    /* a link to a regular file: replace the file, not the link */
    struct stat lst;
    char real[PATH_MAX];
    if (exists && lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode) && realpath(path, real)) {
        if (strlen(real) >= sizeof of->path) {
            swim_error_set(err, path, NULL, NULL, "path too long");
            return SWIM_ERR_IO;
        }
        memcpy(of->path, real, strlen(real) + 1);
    }
    snprintf(of->tmp, sizeof of->tmp, "%s.tmp.XXXXXX", of->path);
    int fd = make_temporary(of);
    if (fd < 0) {
        int e = errno;
        char dir[PATH_MAX];
        snprintf(dir, sizeof dir, "%s", of->path);
        char *slash = strrchr(dir, '/');
        if (slash)
            *slash = '\0';
        struct stat ds;
        if (e == ENOENT && stat(slash ? (*dir ? dir : "/") : ".", &ds) != 0)
            swim_error_set(err, path, NULL, NULL, "cannot create: the folder %s does not exist",
                           slash ? (*dir ? dir : "/") : ".");
        else
            swim_error_set(err, path, NULL, NULL, "cannot create: %s", strerror(e));
        of->tmp[0] = '\0';
        return SWIM_ERR_IO;
    }
    /* the mode (and, for root, the owner) of the file it replaces */
    if (exists) {
        fchmod(fd, st.st_mode & 07777);
        if (geteuid() == 0 && fchown(fd, st.st_uid, st.st_gid) != 0)
            errno = 0; /* keep root's ownership then */
    } else {
        fchmod(fd, new_file_mode());
    }
    of->f = stream_on(fd, &of->error);
    if (!of->f) {
        swim_error_set(err, path, NULL, NULL, "cannot open: %s", strerror(errno));
        swim_outfile_abort(of);
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

static void write_failed(const swim_outfile *of, int error, swim_error *err)
{
    swim_error_set(err, of->path, NULL, NULL, "write failed: %s", strerror(error ? error : EIO));
}

/* Flushes; the first failure is remembered with its reason. */
static int flush_output(swim_outfile *of)
{
    errno = 0;
    if (fflush(of->f) != 0 || ferror(of->f) || of->error) {
        if (!of->error)
            of->error = errno ? errno : EIO;
        return 0;
    }
    return 1;
}

int swim_outfile_ok(swim_outfile *of, swim_error *err)
{
    if (!of->f || !flush_output(of)) {
        write_failed(of, of->error, err);
        return 0;
    }
    return 1;
}

/* Flushes and closes (standard output only flushed); 0 on any failure. */
static int close_output(swim_outfile *of, swim_error *err)
{
    if (!of->f)
        return 0;
    int ok = flush_output(of);
    errno = 0;
    if (of->f != stdout && fclose(of->f) != 0 && ok) {
        ok = 0;
        of->error = errno ? errno : EIO;
    }
    of->f = NULL;
    if (!ok)
        write_failed(of, of->error, err);
    return ok;
}

static int rename_output(swim_outfile *of, swim_error *err)
{
    if (of->in_place)
        return 1;
    if (rename(of->tmp, of->path) != 0) {
        swim_error_set(err, of->path, NULL, NULL, "cannot replace: %s", strerror(errno));
        return 0;
    }
    forget(of);
    of->tmp[0] = '\0';
    return 1;
}

swim_status swim_outfile_commit(swim_outfile *of, swim_error *err)
{
    swim_outfile *one[1] = {of};
    return swim_outfile_commit_all(one, 1, err);
}

swim_status swim_outfile_commit_all(swim_outfile *const *of, int n, swim_error *err)
{
    int ok = 1;
    swim_error later;
    for (int i = 0; i < n; i++)
        if (!close_output(of[i], ok ? err : &later))
            ok = 0; /* the first failure's message stays */
    /* what the command printed on standard output is part of its result:
     * when that failed, no file is replaced either */
    if (ok && (fflush(stdout) != 0 || ferror(stdout))) {
        swim_error_set(err, "standard output", NULL, NULL, "write failed: %s (no output changed)",
                       strerror(errno ? errno : EIO));
        ok = 0;
    }
    for (int i = 0; i < n && ok; i++)
        ok = rename_output(of[i], err);
    for (int i = 0; i < n; i++)
        swim_outfile_abort(of[i]);
    return ok ? SWIM_OK : SWIM_ERR_IO;
}

void swim_outfile_abort(swim_outfile *of)
{
    if (of->f && of->f != stdout)
        fclose(of->f);
    of->f = NULL;
    if (of->tmp[0]) {
        unlink(of->tmp);
        of->tmp[0] = '\0';
    }
    forget(of);
}

int swim_make_dirs(const char *path)
{
    char buf[1024];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        errno = ENAMETOOLONG; /* not a stale errno ("Success") in the message */
        return -1;
    }
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(buf, 0755) != 0 && errno != EEXIST ? -1 : 0;
}

/* ---- a command's set of outputs in one folder ------------------------------ */

static swim_status folder_refused(const char *dir, swim_error *err)
{
    if (!*dir)
        swim_error_text(err, "-d needs a folder name");
    else if (strcmp(dir, "-") == 0)
        swim_error_text(err, "-d - is no folder: the outputs are files, give -d a folder's name");
    else
        return SWIM_OK;
    return SWIM_ERR_INVALID;
}

swim_status swim_outfiles_open(const char *dir, const char *const *names, int n,
                               swim_outfile *out, swim_error *err)
{
    if (folder_refused(dir, err) != SWIM_OK)
        return SWIM_ERR_INVALID;
    if (swim_make_dirs(dir) != 0) {
        swim_error_text(err, "%s: cannot make the folder: %s", dir, strerror(errno));
        return SWIM_ERR_INVALID;
    }
    for (int i = 0; i < n; i++) {
        char path[SWIM_OUTFILE_PATH];
        int too_long = (size_t)snprintf(path, sizeof path, "%s/%s", dir, names[i]) >= sizeof path;
        if (too_long || swim_outfile_open(&out[i], path, err) != SWIM_OK) {
            swim_outfiles_abort(out, i);
            if (too_long)
                swim_error_text(err, "%s: path too long", dir);
            return SWIM_ERR_INVALID;
        }
    }
    return SWIM_OK;
}

swim_status swim_outfiles_check(const char *dir, const char *const *names, int n,
                                swim_error *err)
{
    struct stat st;
    char up[1024];
    if (folder_refused(dir, err) != SWIM_OK)
        return SWIM_ERR_INVALID;
    if (snprintf(up, sizeof up, "%s", dir) >= (int)sizeof up) {
        swim_error_text(err, "%s: path too long", dir);
        return SWIM_ERR_INVALID;
    }
    /* the nearest part of the path that is there */
    while (stat(up, &st) != 0) {
        if (errno != ENOENT) {
            swim_error_text(err, "-d %s: %s: %s", dir, up, strerror(errno));
            return SWIM_ERR_INVALID;
        }
        char *slash = strrchr(up, '/');
        if (!slash)
            snprintf(up, sizeof up, ".");
        else if (slash == up)
            up[1] = '\0';
        else
            *slash = '\0';
    }
    if (!S_ISDIR(st.st_mode)) {
        swim_error_text(err, "-d %s: %s is not a folder", dir, up);
        return SWIM_ERR_INVALID;
    }
    if (access(up, W_OK | X_OK) != 0) {
        swim_error_text(err, "-d %s: %s: %s", dir, up, strerror(errno));
        return SWIM_ERR_INVALID;
    }
    for (int i = 0; i < n && strcmp(up, dir) == 0; i++) {
        char path[SWIM_OUTFILE_PATH];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
            swim_error_text(err, "%s is a folder, not a file", path);
            return SWIM_ERR_INVALID;
        }
    }
    return SWIM_OK;
}

void swim_outfiles_abort(swim_outfile *out, int n)
{
    for (int i = 0; i < n; i++)
        swim_outfile_abort(&out[i]);
}
