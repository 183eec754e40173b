/* Files that must arrive whole and unedited (maps, controller tables): a
 * last line "# checksum fnv1a64 = <16 hex digits>" over every byte before
 * it, and "# key = value" header lines that record the parameters the
 * file was made from, checked against the caller's on load. */
#ifndef SWIM_CHECKED_H
#define SWIM_CHECKED_H

#include <stdint.h>
#include <stdio.h>

#include "swim_ini.h"

#define SWIM_HEADER_MAX 96

/* FNV-1a, 64 bits: of a whole buffer, or continued over more bytes from h
 * (start from SWIM_FNV1A64_INIT). */
#define SWIM_FNV1A64_INIT 14695981039346656037ULL
uint64_t swim_fnv1a64(const char *p, size_t n);
uint64_t swim_fnv1a64_more(uint64_t h, const char *p, size_t n);

/* Sets err to "name:line: message" ("name: message" for line 0) and
 * returns SWIM_ERR_INVALID. */
swim_status swim_error_at(swim_error *err, const char *name, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Writes text and its checksum line to f. */
void swim_checked_write_to(FILE *f, const char *text, size_t size);
/* The same to path, whole or not at all. */
swim_status swim_checked_write(const char *path, const char *text, size_t size,
                               swim_error *err);

/* Checks the last line; *body is the length before it. */
swim_status swim_checked_verify(const char *name, const char *text, size_t size,
                                size_t *body, swim_error *err);

/* Reads a whole file (at most 256 MiB) into a NUL-terminated buffer. */
swim_status swim_read_file(const char *path, char **text, size_t *size, swim_error *err);

typedef struct {
    char key[64];
    char value[1024];       /* the rest of the line, blanks inside kept */
    int line;
} swim_header_kv;

/* The next line of a NUL-terminated text at *cursor, cut at its newline
 * (the text is written to); NULL at the end. Empty lines come back as "",
 * so that a caller counting lines names the right one (strtok would skip
 * them). */
char *swim_next_line(char **cursor);

/* A text file's bytes as a string of its own to walk with swim_next_line
 * (*copy, the caller frees it): SWIM_ERR_INVALID for a NUL byte in it,
 * SWIM_ERR_NOMEM; err names the file (line 0). */
swim_status swim_text_copy(const char *name, const char *text, size_t size, char **copy,
                           swim_error *err);

/* Parses "# key = value"; 0 when the line is not of that form. */
int swim_header_parse(const char *line, swim_header_kv *kv);

/* A file of this layout, read line by line:
 *
 *   FIRST LINE                 (names the kind of file and its format)
 *   # key = value              header lines, up to the column line
 *   col1,col2,...              the column line
 *   rows...                    (empty lines are skipped but counted)
 *   # checksum fnv1a64 = ...   (only when the file is checked)
 *
 * swim_checked_open verifies the checksum (if asked), the first line (what
 * names the kind of file in the error) and
 * reads the header up to the column line; swim_checked_row gives the rows
 * one by one with their line numbers. */
typedef struct {
    const char *name;
    char *copy, *cursor;
    int line;
    swim_header_kv header[SWIM_HEADER_MAX];
    int n_header;
    const char *columns;    /* the column line */
    int columns_line;
} swim_checked_reader;

swim_status swim_checked_open(swim_checked_reader *r, const char *name, const char *text,
                              size_t size, const char *first_line, const char *what,
                              int checked, swim_error *err);
/* The next row and its line number; NULL at the end. */
char *swim_checked_row(swim_checked_reader *r, int *line);
void swim_checked_close(swim_checked_reader *r);

/* The value of key as a number; SWIM_ERR_INVALID (with err) if missing or
 * not a number. */
swim_status swim_header_number(const char *name, const swim_header_kv *kv, int n,
                               const char *key, double *v, swim_error *err);
const swim_header_kv *swim_header_find(const swim_header_kv *kv, int n, const char *key);

#endif
