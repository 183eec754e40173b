/* Points in a plane hashed by square cells, for who is near whom among
 * many robots without looking at every pair: each point in the chain of
 * its cell's bucket (a hash of the cell, a power of two buckets), the
 * nine cells around a place searched. The caller owns the storage. */
#ifndef SWIM_CELLS_H
#define SWIM_CELLS_H

typedef struct {
    double cell;        /* m: the cells' side */
    unsigned mask;      /* the buckets less one (their count a power of two) */
    int *head;          /* mask + 1: each bucket's first point, -1: none */
    int *next;          /* a point a slot: the next in its bucket, -1: none */
    long *cx, *cy;      /* a point a slot: its cell */
    int n;
} swim_cells;

/* The buckets for n points: a power of two, at least 4 and 2 n. */
unsigned swim_cells_buckets(int n);
/* The n points (x, y) into their cells (c's cell, mask and storage set). */
void swim_cells_fill(swim_cells *c, const double *x, const double *y, int n);
/* The points in the nine cells around (x, y), at most max of them, into
 * out (the cells a column at a time from the left, each column from the
 * bottom; in a cell, the last filled first); how many. */
int swim_cells_near(const swim_cells *c, double x, double y, int *out, int max);

#endif
