/* status.c - status codes, their exit codes and descriptions, and the error message helper. */
#include "util.h"

#include <stdarg.h>
#include <stdio.h>

const char *cl_status_name(enum cl_status s)
{
    switch (s) {
#define CL_X_NAME(code, exit_status, text)                                                         \
    case code:                                                                                     \
        return text;
        CL_STATUS_LIST(CL_X_NAME)
#undef CL_X_NAME
    }
    return "unknown status";
}

int cl_status_exit_code(enum cl_status s)
{
    switch (s) {
#define CL_X_EXIT(code, exit_status, text)                                                         \
    case code:                                                                                     \
        return exit_status;
        CL_STATUS_LIST(CL_X_EXIT)
#undef CL_X_EXIT
    }
    return 1;
}

enum cl_status cl_error_set(struct cl_error *e, enum cl_status code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
    }
    return code;
}

static cl_note_fn note_sink; /* set once by main before any work; NULL: notes are dropped */

void cl_note_set(cl_note_fn sink)
{
    note_sink = sink;
}

void cl_note(const char *fmt, ...)
{
    if (!note_sink) {
        return;
    }
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    note_sink(line);
}
