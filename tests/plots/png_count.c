/* Counts a PNG's pixels of one colour in a rectangle, so that a test can
 * say a plot's mark was drawn where it belongs (after rsvg-convert has
 * rendered it): png_count FILE X0 Y0 X1 Y1 RRGGBB [TOLERANCE]. Prints the
 * count; exit 2 on bad input. */
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    if (argc < 7 || argc > 8) {
        fprintf(stderr, "usage: png_count FILE X0 Y0 X1 Y1 RRGGBB [TOLERANCE]\n");
        return 2;
    }
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, argv[1])) {
        fprintf(stderr, "png_count: %s: %s\n", argv[1], im.message);
        return 2;
    }
    im.format = PNG_FORMAT_RGB;
    png_bytep px = malloc(PNG_IMAGE_SIZE(im));
    if (!px || !png_image_finish_read(&im, NULL, px, 0, NULL)) {
        fprintf(stderr, "png_count: %s: %s\n", argv[1], px ? im.message : "out of memory");
        return 2;
    }
    long x0 = atol(argv[2]), y0 = atol(argv[3]), x1 = atol(argv[4]), y1 = atol(argv[5]);
    unsigned long rgb = strtoul(argv[6], NULL, 16);
    int want[3] = {(int)(rgb >> 16) & 255, (int)(rgb >> 8) & 255, (int)rgb & 255};
    int tol = argc == 8 ? atoi(argv[7]) : 24;
    long count = 0;
    for (long y = y0 < 0 ? 0 : y0; y < y1 && y < (long)im.height; y++)
        for (long x = x0 < 0 ? 0 : x0; x < x1 && x < (long)im.width; x++) {
            png_bytep p = px + 3 * (y * (long)im.width + x);
            int near = 1;
            for (int c = 0; c < 3; c++)
                near &= abs(p[c] - want[c]) <= tol;
            count += near;
        }
    printf("%ld\n", count);
    free(px);
    return 0;
}
