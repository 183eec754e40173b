/* The program's version and the commit it was built from, for --version
 * and for the headers of every file it writes. */
#ifndef SWIM_VERSION_H
#define SWIM_VERSION_H

#define SWIM_VERSION "0.8.1"

/* "0.5.0 (commit 1a2b3c4)", or "(commit unknown)" outside a git checkout. */
const char *swim_version(void);

#endif
