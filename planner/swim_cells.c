/* Points hashed by square cells (swim_cells.h). */
#include "swim_cells.h"

#include <math.h>

static unsigned bucket_of(long cx, long cy, unsigned mask)
{
    return (unsigned)((unsigned long)cx * 73856093UL ^ (unsigned long)cy * 19349663UL) & mask;
}

unsigned swim_cells_buckets(int n)
{
    unsigned size = 4;
    while (size < 2u * (unsigned)n)
        size *= 2;
    return size;
}

void swim_cells_fill(swim_cells *c, const double *x, const double *y, int n)
{
    c->n = n;
    for (unsigned k = 0; k <= c->mask; k++)
        c->head[k] = -1;
    for (int i = 0; i < n; i++) {
        c->cx[i] = (long)floor(x[i] / c->cell);
        c->cy[i] = (long)floor(y[i] / c->cell);
        unsigned h = bucket_of(c->cx[i], c->cy[i], c->mask);
        c->next[i] = c->head[h];
        c->head[h] = i;
    }
}

int swim_cells_near(const swim_cells *c, double x, double y, int *out, int max)
{
    long cx = (long)floor(x / c->cell), cy = (long)floor(y / c->cell);
    int n = 0;
    for (long ox = -1; ox <= 1; ox++)
        for (long oy = -1; oy <= 1; oy++)
            for (int j = c->head[bucket_of(cx + ox, cy + oy, c->mask)]; j >= 0 && n < max;
                 j = c->next[j])
                if (c->cx[j] == cx + ox && c->cy[j] == cy + oy) /* not another cell's */
                    out[n++] = j;
    return n;
}
