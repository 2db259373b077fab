/*
 * testutil.h - what the test programs share: cmocka, a scratch folder per
 * test program, and small file helpers.
 */
#ifndef VL_TESTUTIL_H
#define VL_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "vlib.h"

/* A fresh scratch folder for this test program (made on first use under
 * $TMPDIR or /tmp, removed at exit unless VLT_KEEP is set);
 * vlt_path("x.vlb") names a file in it. */
const char *vlt_dir(void);
const char *vlt_path(const char *name);   /* static buffer, 8 rotating slots */

/* Write n bytes to path; 0 on failure. */
int vlt_write_file(const char *path, const void *bytes, size_t n);

/* Read a whole file (malloc'd, NUL-terminated); NULL on failure. */
char *vlt_read_file(const char *path, size_t *n);

/* assert that the latest command left code */
#define assert_vlerror(code) assert_int_equal(vlError(), (code))

#endif
