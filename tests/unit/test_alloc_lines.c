/*
 * test_alloc_lines.c - vl_calloc_lines (util/alloc.c), the allocation of
 * what the render workers write: aligned on a cache line, zeroed to the
 * end of its last line, NULL for a size past size_t, and failing on
 * demand as every allocation does (vl_alloc_fail_at).
 */
#include <stdint.h>

#include "testutil.h"
#include "util/util.h"

static void test_lines_of_its_own(void **state)
{
    (void)state;
    unsigned char *p = vl_calloc_lines(3, 5);
    assert_non_null(p);
    assert_int_equal((uintptr_t)p % VL_CACHE_LINE, 0);
    for (int i = 0; i < VL_CACHE_LINE; i++)   /* the line's rest is its own too */
        assert_int_equal(p[i], 0);
    vl_free(p);
    assert_null(vl_calloc_lines(SIZE_MAX / 2, 4));
    long before = vl_alloc_count();
    vl_free(vl_calloc_lines(1, 1));
    assert_int_equal(vl_alloc_count(), before + 1);   /* counted as the fault tests count */
    vl_alloc_fail_at(1);
    assert_null(vl_calloc_lines(1, 1));
    assert_non_null(p = vl_calloc_lines(1, 1));
    vl_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lines_of_its_own),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
