/* json_check FILE: exit 0 when FILE is one JSON value (cJSON's parser, to
 * its end) in valid UTF-8 (RFC 3629: no overlong form, no surrogate, at
 * most U+10FFFF); else a line saying what is wrong, exit 1. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>

static long bad_utf8(const unsigned char *s, long n)
{
    for (long i = 0; i < n;) {
        unsigned c = s[i];
        int len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
        if (!len || i + len > n)
            return i;
        unsigned long cp = len == 1 ? c : c & (0x3F >> (len - 1));
        for (int k = 1; k < len; k++) {
            if ((s[i + k] & 0xC0) != 0x80)
                return i;
            cp = cp << 6 | (s[i + k] & 0x3F);
        }
        static const unsigned long least[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < least[len] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            return i;
        i += len;
    }
    return -1;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: json_check FILE\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    static unsigned char buf[1 << 20];
    long n = (long)fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    long at = bad_utf8(buf, n);
    if (at >= 0) {
        fprintf(stderr, "%s: not UTF-8 at byte %ld\n", argv[1], at);
        return 1;
    }
    const char *end = NULL;
    cJSON *j = cJSON_ParseWithOpts((const char *)buf, &end, 1);
    if (!j) {
        fprintf(stderr, "%s: not JSON at byte %ld\n", argv[1], end ? (long)(end - (char *)buf) : -1);
        return 1;
    }
    cJSON_Delete(j);
    return 0;
}
