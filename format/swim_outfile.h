/* Output files written whole or not at all.
 *
 * A regular file (or a path that does not exist yet) is written to a
 * temporary beside it, which is renamed over it only when every write and
 * the close succeeded; the file keeps its mode (a new one gets 0666 less
 * the umask). Anything else that exists (a character device such as
 * /dev/null, a FIFO) is written in place, never replaced, and "-" is
 * standard output. A directory in the way, or a folder that does not
 * exist, is refused when the output is opened, before any work.
 *
 * A command with several outputs commits them together
 * (swim_outfile_commit_all): all are closed first, and renamed only if
 * every one was written whole. Temporaries are registered while they
 * live: swim_outfile_guard() removes them on SIGINT, SIGTERM and SIGHUP
 * and at exit, and ignores SIGXFSZ so that a file size limit is a write
 * error (EFBIG) like a full disk. Long writers call swim_outfile_ok() as
 * they go, so that a full disk stops the work at once. A swim_outfile must
 * stay where it was opened (its stream reports into it). */
#ifndef SWIM_OUTFILE_H
#define SWIM_OUTFILE_H

#include <stdio.h>
#include "swim_ini.h"

#define SWIM_OUTFILE_PATH 1100

typedef struct {
    FILE *f;
    char path[SWIM_OUTFILE_PATH];
    char tmp[SWIM_OUTFILE_PATH + 16]; /* empty when written in place */
    int slot;                         /* 1 + its place among the live temporaries, 0: none */
    int in_place;                     /* a device, FIFO or standard output */
    int error;                        /* errno of the first failed write, 0: none */
} swim_outfile;

/* Signal handlers and the exit hook; once, at the start of main. */
void swim_outfile_guard(void);

swim_status swim_outfile_open(swim_outfile *of, const char *path, swim_error *err);
/* 1 while every write so far succeeded; else err says why. */
int swim_outfile_ok(swim_outfile *of, swim_error *err);
/* Closes and renames; on any earlier write error removes the temporary. */
swim_status swim_outfile_commit(swim_outfile *of, swim_error *err);
/* Closes all, then renames all, or on any failure removes every
 * temporary and renames none. */
swim_status swim_outfile_commit_all(swim_outfile *const *of, int n, swim_error *err);
/* Drops the output: the temporary is removed (a no-op for a closed one). */
void swim_outfile_abort(swim_outfile *of);

/* A command's outputs: names[0..n) in the folder dir (made if missing),
 * all opened or none (SWIM_ERR_INVALID and err's line). */
swim_status swim_outfiles_open(const char *dir, const char *const *names, int n,
                               swim_outfile *out, swim_error *err);
/* Whether they could be opened, changing nothing (no folder made): dir a
 * folder, or missing below a folder that takes new entries; no name in it
 * a folder. SWIM_ERR_INVALID and err's line when not. */
swim_status swim_outfiles_check(const char *dir, const char *const *names, int n,
                                swim_error *err);
void swim_outfiles_abort(swim_outfile *out, int n);

/* mkdir -p (mode 0755); 0 on success, else -1 and errno. */
int swim_make_dirs(const char *path);

/* At the start of a program: a standard descriptor that is closed is held
 * by /dev/null (no output file may take it), and standard output closed
 * makes "-" an output that cannot be opened. */
void swim_outfile_guard_stdio(void);

#endif
