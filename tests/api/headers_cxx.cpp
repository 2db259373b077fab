/*
 * headers_cxx.cpp - the public headers compile on their own as C++11
 * (-std=c++11 -pedantic-errors), included twice, and give what API.md
 * says: the types, distinct field bits, the convenience macros; and the
 * program links against the shared library, which shows the extern "C"
 * guards work (C++ names would not resolve).  Exits non-zero on a mismatch.
 */
#include "vlu.h"
#include "vlib.h"
#include "vlu.h"
#include "vlib.h"

#include <stdio.h>
#include <string.h>

static int failures;

#define CHECK(cond)                                                        \
    do {                                                                   \
        if (!(cond)) {                                                     \
            fprintf(stderr, "%s:%d: %s\n", __FILE__, __LINE__, #cond);     \
            failures++;                                                    \
        }                                                                  \
    } while (0)

int main(void)
{
    static const int fields[] = {VL_O, VL_R, VL_G, VL_B, VL_KA, VL_KD, VL_KS, VL_N, VL_RFR, VL_F};
    int seen = 0;
    for (int i = 0; i < 10; i++) {
        CHECK(fields[i] > 0 && (fields[i] & (fields[i] - 1)) == 0);
        CHECK(!(seen & fields[i]));
        seen |= fields[i];
    }
    CHECK(sizeof(vlbool) == sizeof(char) && sizeof(vlenum) == sizeof(unsigned char));
    CHECK((vlenum)-1 > 0);
    CHECK(sizeof(vlfloat) == sizeof(double) && sizeof(vlint) == sizeof(int));
    CHECK(sizeof(vlvector) == 3 * sizeof(vlfloat));
    CHECK(VL_FALSE == 0 && VL_TRUE == 1 && ERR_OK == 0);
    {
        const double att[3] = {VL_NOATTENUATION}, white[3] = {WHITE}, red[3] = {RED};
        CHECK(att[0] == 1. && att[1] == 0. && att[2] == 0.);
        CHECK(white[0] == 1. && white[1] == 1. && white[2] == 1.);
        CHECK(red[0] == 1. && red[1] == 0. && red[2] == 0.);
    }
    {
        vlcamera c = {{0., 0., 0.}, {0., 0., 1.}, {0., 1., 0.}, 1., {1., 1.}, VL_PERSPECTIVE};
        vlvoxelize v = {VL_O, {0., 0., 0.}, {1., 1., 1.}, 0., 1., {2, 2, 2}, VL_UINT8, VL_BIG, NULL};
        CHECK(c.type == VL_PERSPECTIVE && v.dim[2] == 2 && v.endian == VL_BIG);
    }
    /* linked: before vlInit the flag is ERR_OK and commands do nothing */
    CHECK(vlError() == ERR_OK);
    vlScale(-1., 1., 1.);
    CHECK(vlError() == ERR_OK);
    CHECK(strcmp(vlErrorString(ERR_OUTSIDESCOPE), "ERR_OUTSIDESCOPE") == 0);
    if (failures)
        fprintf(stderr, "headers_cxx: %d checks failed\n", failures);
    return failures != 0;
}
