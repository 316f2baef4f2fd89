/* util.c - the small things of util.h, each written once for the scene, the systems and the runs. */
#include "util.h"

#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

int cl_util_is_sweep(const char *v)
{
    return strncmp(v, "range(", 6) == 0 || v[0] == '[';
}

int cl_util_parse_bool(const char *v, int *out)
{
    static const char *yes[] = {"on", "true", "yes", "1"}, *no[] = {"off", "false", "no", "0"};
    for (int i = 0; i < 4; i++) {
        if (strcmp(v, yes[i]) == 0) {
            *out = 1;
            return 0;
        }
        if (strcmp(v, no[i]) == 0) {
            *out = 0;
            return 0;
        }
    }
    return -1;
}

void cl_util_trim(char *s)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) {
        s[--n] = '\0';
    }
    size_t b = 0;
    while (isspace((unsigned char)s[b])) {
        b++;
    }
    memmove(s, s + b, n - b + 1);
}

const char *cl_util_where(const char *path, int line, char *buf, size_t len)
{
    if (line > 0) {
        snprintf(buf, len, "%.600s:%d", path, line);
    } else if (line == 0) {
        snprintf(buf, len, "--set");
    } else {
        snprintf(buf, len, "%.600s", path);
    }
    return buf;
}

int cl_util_levenshtein(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    int row[128];
    if (la > 120 || lb > 120) {
        return 1000;
    }
    for (int j = 0; j <= lb; j++) {
        row[j] = j;
    }
    for (int i = 1; i <= la; i++) {
        int prev = row[0];
        row[0] = i;
        for (int j = 1; j <= lb; j++) {
            int cur = row[j];
            int sub = prev + (tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]));
            int best = row[j] + 1 < row[j - 1] + 1 ? row[j] + 1 : row[j - 1] + 1;
            row[j] = sub < best ? sub : best;
            prev = cur;
        }
    }
    return row[lb];
}

const char *cl_util_suggest(const char *word, const char *const *names, int n, char *buf, size_t len)
{
    const char *dot = strrchr(word, '.'), *near = NULL;
    int best = 1000;
    for (int i = 0; i < n; i++) {
        int d = cl_util_levenshtein(word, names[i]);
        /* also compare the part after the last dot (right name, wrong group) */
        const char *kd = strrchr(names[i], '.');
        if (dot && kd && strcmp(dot, kd) == 0) {
            d = d < 2 ? d : 2;
        }
        if (d < best) {
            best = d;
            near = names[i];
        }
    }
    int limit = (int)strlen(word) / 3 + 1;
    if (near && near[0] && best <= (limit > 3 ? 3 : limit)) {
        snprintf(buf, len, "%s", near);
        return buf;
    }
    return NULL;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double cl_util_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double cl_util_clock_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cl_util_random_hex(char *hex, int digits)
{
    static unsigned long count;
    unsigned char b[16];
    digits = digits < 0 ? 0 : digits > 32 ? 32 : digits;
    size_t nb = (size_t)(digits + 1) / 2;
    if (getrandom(b, nb, GRND_NONBLOCK) != (ssize_t)nb) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        uint64_t v = (uint64_t)ts.tv_nsec * 2654435761u ^ (uint64_t)ts.tv_sec ^ ((uint64_t)getpid() << 44) ^
                     ((uint64_t)++count << 32);
        for (size_t i = 0; i < nb; i++) {
            b[i] = (unsigned char)(v >> (8 * (i % 8))) ^ (unsigned char)(i * 131);
        }
    }
    for (int i = 0; i < digits; i++) {
        hex[i] = "0123456789abcdef"[i % 2 ? b[i / 2] & 15 : b[i / 2] >> 4];
    }
    hex[digits] = '\0';
}
