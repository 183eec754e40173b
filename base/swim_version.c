/* The version string; the build writes the commit into build/commit.h. */
#include "swim_version.h"

#include "commit.h"

const char *swim_version(void)
{
    return SWIM_VERSION " (commit " SWIM_GIT_COMMIT ")";
}
