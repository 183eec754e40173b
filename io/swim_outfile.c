/* Output files written to a temporary and renamed when complete. */
#include "swim_outfile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

swim_status swim_outfile_open(swim_outfile *of, const char *path, swim_error *err)
{
    memset(of, 0, sizeof *of);
    if (strlen(path) >= sizeof of->path) {
        swim_error_set(err, path, NULL, NULL, "path too long");
        return SWIM_ERR_IO;
    }
    snprintf(of->path, sizeof of->path, "%s", path);
    snprintf(of->tmp, sizeof of->tmp, "%s.tmp.XXXXXX", path);
    int fd = mkstemp(of->tmp);
    if (fd < 0) {
        swim_error_set(err, path, NULL, NULL, "cannot create: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    fchmod(fd, 0644); /* mkstemp makes 0600; outputs are ordinary files */
    of->f = fdopen(fd, "w");
    if (!of->f) {
        close(fd);
        unlink(of->tmp);
        swim_error_set(err, path, NULL, NULL, "cannot open: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

swim_status swim_outfile_commit(swim_outfile *of, swim_error *err)
{
    int failed = ferror(of->f);
    if (fclose(of->f) != 0)
        failed = 1;
    of->f = NULL;
    if (failed || rename(of->tmp, of->path) != 0) {
        swim_error_set(err, of->path, NULL, NULL, "write failed: %s",
                       strerror(errno ? errno : EIO));
        unlink(of->tmp);
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

void swim_outfile_abort(swim_outfile *of)
{
    if (of->f) {
        fclose(of->f);
        of->f = NULL;
        unlink(of->tmp);
    }
}
