/*
 * image.c - images as datasets and images as files.
 *
 * Reading: PNM (P1-P6, maxval up to 65535) natively, everything else
 * stb_image knows (PNG, JPEG, BMP, TGA, GIF, PSD, HDR, PIC) through it.
 * An image of w x h pixels becomes a w x h x 1 dataset with one channel
 * per component (grey 1, grey+alpha 2, RGB 3, RGBA 4), row 0 of the
 * file at j = h-1 (API.md semantics 12), as uint8 or, for maxval > 255 and
 * 16-bit PNG, uint16; min 0 and max the format's largest value (PNM:
 * maxval; bitmaps are 0 black, 255 white), normalise range [0,1].
 *
 * Writing (vli_image_write, always through vli_write_atomic): PPM and
 * PGM natively, 8 or 16 bits (big-endian, as the format says); PNG, BMP,
 * TGA and JPEG through stb_image_write, except 16-bit PNG, which stb
 * cannot write: that one (and any PNG in a build without stb) is written
 * natively, uncompressed (stored deflate blocks), which every PNG reader
 * accepts.  BMP, TGA and JPEG are 8-bit only.
 *
 * Debian's libstb already contains the stb implementations, so neither
 * STB_IMAGE_IMPLEMENTATION nor STB_IMAGE_WRITE_IMPLEMENTATION is defined.
 */
#include <ctype.h>
#include <limits.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "io/io.h"
#include "util/util.h"

#ifdef VLIB_HAVE_STB
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>
#endif

#define JPEG_QUALITY 95

/* ---- reading PNM ----------------------------------------------------------- */

/* Skip blanks and '#' comments up to the next token; 0 at the end. */
static int pnm_skip(FILE *f)
{
    for (;;) {
        int c = getc(f);
        if (c == '#') {
            while ((c = getc(f)) != EOF && c != '\n' && c != '\r')
                continue;
        }
        if (c == EOF)
            return 0;
        if (!isspace(c)) {
            ungetc(c, f);
            return 1;
        }
    }
}

/* The next decimal number, at most max; -1 when there is none or it is
 * larger. */
static long pnm_number(FILE *f, long max)
{
    if (!pnm_skip(f))
        return -1;
    long v = 0;
    int c, digits = 0;
    while ((c = getc(f)) != EOF && c >= '0' && c <= '9') {
        if (v > (max - (c - '0')) / 10)
            return -1;
        v = v * 10 + (c - '0');
        digits++;
    }
    if (c != EOF)
        ungetc(c, f);
    return digits ? v : -1;
}

/* Put sample v at index n of a uint8 or uint16 store. */
static void put_sample(vld_store *s, size_t n, unsigned v)
{
    if (s->type == VL_UINT16)
        ((uint16_t *)s->data)[n] = (uint16_t)v;
    else
        ((uint8_t *)s->data)[n] = (uint8_t)v;
}

/* One row of w pixels (c samples each) from f into the store at n. */
static int pnm_row(FILE *f, int kind, long maxval, vld_store *s, size_t n, int w, int c)
{
    size_t count = (size_t)w * (size_t)c;
    switch (kind) {
    case 1:
        for (size_t i = 0; i < count; i++) {
            int ch = pnm_skip(f) ? getc(f) : EOF;
            if (ch != '0' && ch != '1')
                return 0;
            put_sample(s, n + i, ch == '1' ? 0 : 255);
        }
        return 1;
    case 4:
        for (size_t i = 0, byte = 0; i < count; i++) {
            if (i % 8 == 0) {
                int ch = getc(f);
                if (ch == EOF)
                    return 0;
                byte = (size_t)ch;
            }
            put_sample(s, n + i, (byte >> (7 - i % 8)) & 1 ? 0 : 255);
        }
        return 1;
    case 2:
    case 3:
        for (size_t i = 0; i < count; i++) {
            long v = pnm_number(f, maxval);
            if (v < 0)
                return 0;
            put_sample(s, n + i, (unsigned)v);
        }
        return 1;
    default: {
        int wide = s->type == VL_UINT16;
        unsigned char *row = (unsigned char *)s->data + n * (wide ? 2 : 1);
        if (fread(row, wide ? 2 : 1, count, f) != count)
            return 0;
        /* big-endian pairs to native, in place (a pair is read before it is written) */
        for (size_t i = 0; i < count; i++) {
            unsigned v = wide ? vli_get16(row + 2 * i, VL_BIG) : row[i];
            if (v > (unsigned long)maxval)
                return 0;
            if (wide)
                ((uint16_t *)s->data)[n + i] = (uint16_t)v;
        }
        return 1;
    }
    }
}

vlenum vli_pnm_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    FILE *f = src->f;
    int p = getc(f), kind = getc(f) - '0';
    if (p != 'P' || kind < 1 || kind > 6)
        return vli_fail(why, ERR_FILEERROR, "not a PNM file");
    int bitmap = kind == 1 || kind == 4, plain = kind <= 3;
    int c = kind == 3 || kind == 6 ? 3 : 1;
    long w = pnm_number(f, INT_MAX), h = pnm_number(f, INT_MAX);
    long maxval = bitmap ? 1 : pnm_number(f, 65535);
    if (w < 1 || h < 1 || maxval < 1)
        return vli_fail(why, ERR_FILEERROR, "bad PNM header (width, height, maxval)");
    if (!plain && !isspace(getc(f)))
        return vli_fail(why, ERR_FILEERROR, "bad PNM header (no blank before the data)");

    /* the data must be there before anything is allocated for it: binary
     * rows have a known size, plain samples take at least a byte each */
    size_t need;
    int ok = vl_mul_size((size_t)w, (size_t)c, &need)
             && vl_mul_size(need, (size_t)h, &need);
    if (ok && kind == 4)
        ok = vl_mul_size(((size_t)w + 7) / 8, (size_t)h, &need);
    else if (ok && !plain && maxval > 255)
        ok = vl_mul_size(need, 2, &need);
    struct stat st;
    off_t at = ftello(f);
    if (!ok || fstat(fileno(f), &st) != 0 || at < 0 || (uintmax_t)(st.st_size - at) < need)
        return vli_fail(why, ERR_FILEERROR, "PNM data shorter than %ld x %ld pixels", w, h);

    vld_store *s;
    int dim[3] = {(int)w, (int)h, 1};
    vlenum e = vld_store_new(&s, dim, c, maxval > 255 ? VL_UINT16 : VL_UINT8);
    if (e != ERR_OK)
        return e == ERR_BADPARAMS ? vli_fail(why, ERR_FILEERROR, "PNM too large") : e;
    for (long r = 0; r < h; r++)
        if (!pnm_row(f, kind, maxval, s, (size_t)(h - 1 - r) * (size_t)w * (size_t)c, (int)w, c)) {
            vld_store_release(s);
            return vli_fail(why, ERR_FILEERROR, "bad or missing PNM data in row %ld", r);
        }
    double range[2] = {0, bitmap ? 255 : (double)maxval};
    snprintf(src->format, sizeof src->format, "PNM (P%d)", kind);
    return vli_channels(s, range, out, k);
}

/* ---- reading through stb ----------------------------------------------- */

#ifdef VLIB_HAVE_STB
/* The name of the image format that the n bytes b begin with, by its
 * magic number (TGA has none). */
static const char *stb_format(const unsigned char *b, size_t n)
{
    static const struct { const char *magic; size_t n; const char *name; } magics[] = {
        {"\x89PNG", 4, "PNG"}, {"\xff\xd8", 2, "JPEG"}, {"BM", 2, "BMP"}, {"GIF8", 4, "GIF"},
        {"8BPS", 4, "PSD"}, {"\x53\x80\xf6\x34", 4, "PIC"},
    };
    for (size_t i = 0; i < sizeof magics / sizeof magics[0]; i++)
        if (n >= magics[i].n && memcmp(b, magics[i].magic, magics[i].n) == 0)
            return magics[i].name;
    return "TGA";
}

/* What stb is not shown.  stb_image (2.27, Debian 12's libstb) trusts
 * its input in three ways that a hostile file turns into harm, so these
 * checks run before any stbi_ call:
 *   - a JPEG Huffman table (DHT) whose 16 code counts add up to more than
 *     256 makes stbi__build_huffman write past its 257-entry table (stb
 *     issues 1289 and 1291, fixed in 2.28): every DHT segment stb could
 *     reach is checked (jpeg_tables_ok);
 *   - a PNG chunk's length is believed, and stb grows its buffer to it
 *     (up to 1 GB) before reading: a chunk must fit in the file
 *     (png_chunks_ok);
 *   - the image size of the header is believed: a 27-byte TGA claiming
 *     12305 x 12810 x 4 has stb allocate 630 MB and decode zeros past the
 *     end.  No format stb reads packs more than about 2730 bytes of pixels
 *     into one byte of file (deflate about 1032:1, GIF's LZW 2730:1), so
 *     an image of more than 4096 times the file's size (plus 1 MiB) is
 *     refused (VLI_STB_RATIO; docs/reference/limits.md).
 * stb is handed the file in memory, not the FILE (reading through its
 * callbacks it rewinds only within its first 128 bytes, so after a format
 * probe that read further it parses bytes that are not the file's), and
 * the checks walk that same memory: they see what stb sees. */
#define VLI_STB_RATIO 4096.0

/* The bytes of a file being checked: next_byte gives the byte at `at` and
 * moves on, EOF past the end, as getc does; `at` may be moved past the
 * end (a skip), as fseek may. */
typedef struct stb_bytes {
    const unsigned char *b;
    size_t n, at;
} stb_bytes;

static int next_byte(stb_bytes *m)
{
    return m->at < m->n ? m->b[m->at++] : EOF;
}

/* Walk a JPEG from its start as stb's parser can: segments with a length
 * are skipped (a DHT's tables checked), entropy-coded data is scanned for
 * the next marker (FF then a byte that is not 00, a fill FF or a restart),
 * bytes between segments are skipped one by one, up to EOI.  0 when a DHT
 * table holds more than 256 codes or runs past its segment. */
static int jpeg_tables_ok(stb_bytes *m)
{
    int c;
    while ((c = next_byte(m)) != EOF) {
        if (c != 0xff)
            continue;
        while ((c = next_byte(m)) == 0xff)
            continue;
        if (c == EOF || c == 0xd9)                  /* EOI: stb reads no further */
            break;
        if (c == 0x00 || c == 0x01 || (c >= 0xd0 && c <= 0xd8))
            continue;                               /* stuffing, TEM, RSTn, SOI: no length */
        if (m->n - m->at < 2)
            break;
        long len = (long)vli_get16(m->b + m->at, VL_BIG) - 2;
        m->at += 2;
        if (c != 0xc4) {
            if (len > 0)
                m->at += (size_t)len;
            continue;                               /* after SOS: the scan is scanned */
        }
        while (len > 0) {
            int q = next_byte(m), n = 0;
            for (int i = 0; i < 16; i++) {
                int b = next_byte(m);
                n += b == EOF ? 0 : b;              /* stb reads zeros past the end */
            }
            if (n > 256 || 17 + n > len)
                return 0;
            if (q == EOF)
                return 1;
            m->at += (size_t)n;
            len -= 17 + n;
        }
    }
    return 1;
}

/* Every chunk of a PNG of `size` bytes b up to IEND fits in the file. */
static int png_chunks_ok(const unsigned char *b, uintmax_t size)
{
    uintmax_t at = 8;
    while (at + 8 <= size) {
        uintmax_t len = vli_get32(b + at, VL_BIG);
        if (len > size - at - 8 || size - at - 8 - len < 4)
            return 0;                                 /* data and CRC past the end */
        if (memcmp(b + at + 4, "IEND", 4) == 0)
            return 1;
        at += 12 + len;
    }
    return 1;                                         /* no IEND: stb refuses it */
}

/* ERR_OK when the `size` bytes of a file stb is to read pass the checks
 * above. */
static vlenum stb_precheck(const stbi_uc *bytes, uintmax_t size, char why[VLI_WHY])
{
    stb_bytes m = {bytes, (size_t)size, 0};
    /* a JPEG by its first byte: stb skips fill bytes before SOI */
    if (size >= 1 && bytes[0] == 0xff && !jpeg_tables_ok(&m))
        return vli_fail(why, ERR_FILEERROR, "bad JPEG Huffman table");
    if (size >= 8 && memcmp(bytes, "\x89PNG\r\n\x1a\n", 8) == 0 && !png_chunks_ok(bytes, size))
        return vli_fail(why, ERR_FILEERROR, "bad PNG: a chunk runs past the end of the file");
    int w, h, c;
    if (stbi_info_from_memory(bytes, (int)size, &w, &h, &c)) {
        if ((double)w * h * c > VLI_STB_RATIO * (double)size + (1 << 20))
            return vli_fail(why, ERR_FILEERROR, "%d x %d pixels of %d channels cannot be in %ju bytes", w,
                            h, c, size);
    }
    return ERR_OK;
}

vlenum vli_stb_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    if (src->size > INT_MAX)   /* stb counts a file's bytes in an int */
        return vli_fail(why, ERR_FILEERROR, "an image file of %ju bytes is more than stb reads", src->size);
    int len = (int)src->size;
    stbi_uc *bytes = vl_malloc(len > 0 ? (size_t)len : 1);
    if (!bytes)
        return vli_fail(why, ERR_INSUFFICIENTMEMORY, "no memory for a file of %d bytes", len);
    if (fread(bytes, 1, (size_t)len, src->f) != (size_t)len) {
        vl_free(bytes);
        return vli_fail(why, ERR_FILEERROR, "cannot read the file");
    }
    vlenum pre = stb_precheck(bytes, src->size, why);
    if (pre != ERR_OK) {
        vl_free(bytes);
        return pre;
    }
    const char *name = stb_format(bytes, (size_t)len);
    int w, h, c, wide = stbi_is_16_bit_from_memory(bytes, len);
    void *px = wide ? (void *)stbi_load_16_from_memory(bytes, len, &w, &h, &c, 0)
                    : (void *)stbi_load_from_memory(bytes, len, &w, &h, &c, 0);
    vl_free(bytes);
    if (!px) {
        const char *r = stbi_failure_reason();
        if (r && strcmp(r, "outofmem") == 0)
            return ERR_INSUFFICIENTMEMORY;
        return vli_fail(why, ERR_FILEERROR, "unknown format or bad image (%s)", r ? r : "stb");
    }
    vld_store *s;
    int dim[3] = {w, h, 1};
    vlenum e = vld_store_new(&s, dim, c, wide ? VL_UINT16 : VL_UINT8);
    if (e == ERR_OK) {
        size_t row = (size_t)w * (size_t)c * (wide ? 2 : 1);
        for (int r = 0; r < h; r++)
            memcpy((char *)s->data + (size_t)(h - 1 - r) * row, (char *)px + (size_t)r * row, row);
    }
    stbi_image_free(px);
    if (e != ERR_OK)
        return e == ERR_BADPARAMS ? vli_fail(why, ERR_FILEERROR, "bad image size") : e;
    double range[2] = {0, wide ? 65535 : 255};
    snprintf(src->format, sizeof src->format, "%s", name);
    return vli_channels(s, range, out, k);
}
#else
vlenum vli_stb_read(vli_file *src, vld_dataset **out, int *k, char why[VLI_WHY])
{
    (void)src;
    (void)out;
    (void)k;
    return vli_fail(why, ERR_FILEERROR, "unknown format (built without stb: VLB and PNM only)");
}
#endif

/* ---- writing -------------------------------------------------------------- */

enum { FMT_PPM, FMT_PGM, FMT_PNG, FMT_BMP, FMT_TGA, FMT_JPG };

/* The format named by the suffix of path; PPM for anything unknown. */
static int format_of(const char *path)
{
    static const struct { const char *suffix; int fmt; } names[] = {
        {"pgm", FMT_PGM}, {"ppm", FMT_PPM}, {"png", FMT_PNG}, {"bmp", FMT_BMP},
        {"tga", FMT_TGA}, {"jpg", FMT_JPG}, {"jpeg", FMT_JPG},
    };
    const char *dot = strrchr(path, '.');
    if (!dot || strchr(dot, '/'))
        return FMT_PPM;
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcasecmp(dot + 1, names[i].suffix) == 0)
            return names[i].fmt;
    return FMT_PPM;
}

typedef struct img_job {
    int w, h, c, bits, fmt;
    const void *pixels;
} img_job;

/* Sample n (channels included) of the job's pixels. */
static unsigned img_sample(const img_job *j, size_t n)
{
    return j->bits == 16 ? ((const uint16_t *)j->pixels)[n] : ((const uint8_t *)j->pixels)[n];
}

/* PPM (P6) or PGM (P5): grey is the Rec. 601 luma of colour pixels,
 * colour the grey replicated; alpha is dropped. */
static vlenum pnm_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    const img_job *j = misc;
    int grey = j->fmt == FMT_PGM, oc = grey ? 1 : 3, bps = j->bits / 8;
    fprintf(f, "P%c\n%d %d\n%d\n", grey ? '5' : '6', j->w, j->h, j->bits == 16 ? 65535 : 255);
    if (!grey && j->c == 3 && bps == 1) {   /* 8-bit RGB: the pixels as they are */
        size_t n = (size_t)j->w * (size_t)j->h * 3;
        if (fwrite(j->pixels, 1, n, f) != n)
            return vli_fail(why, ERR_FILEERROR, "write failed");
        return ERR_OK;
    }
    unsigned char *row = vl_malloc((size_t)j->w * (size_t)(oc * bps));
    if (!row)
        return ERR_INSUFFICIENTMEMORY;
    for (int y = 0; y < j->h; y++) {
        unsigned char *p = row;
        for (int x = 0; x < j->w; x++) {
            size_t n = ((size_t)y * (size_t)j->w + (size_t)x) * (size_t)j->c;
            unsigned v[3];
            for (int i = 0; i < 3; i++)
                v[i] = img_sample(j, n + (j->c >= 3 ? (size_t)i : 0));
            if (grey)
                v[0] = (299 * v[0] + 587 * v[1] + 114 * v[2] + 500) / 1000;
            for (int i = 0; i < oc; i++) {
                if (bps == 2)
                    *p++ = (unsigned char)(v[i] >> 8);
                *p++ = (unsigned char)(v[i] & 255);
            }
        }
        if (fwrite(row, 1, (size_t)(p - row), f) != (size_t)(p - row)) {
            vl_free(row);
            return vli_fail(why, ERR_FILEERROR, "write failed");
        }
    }
    vl_free(row);
    return ERR_OK;
}

/* ---- native PNG (uncompressed) ---- */

#define PNG_BLOCK 65535              /* largest stored deflate block */

static void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

static uint32_t crc_update(const uint32_t table[256], uint32_t crc, const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        crc = table[(crc ^ p[i]) & 255] ^ (crc >> 8);
    return crc;
}

static void png_chunk(FILE *f, const uint32_t table[256], const char *type,
                      const unsigned char *data, size_t n)
{
    unsigned char b[4];
    put_be32(b, (uint32_t)n);
    fwrite(b, 1, 4, f);
    fwrite(type, 1, 4, f);
    if (n)                           /* IEND has no data (and data may be NULL) */
        fwrite(data, 1, n, f);
    uint32_t crc = crc_update(table, 0xffffffffu, (const unsigned char *)type, 4);
    put_be32(b, crc_update(table, crc, data, n) ^ 0xffffffffu);
    fwrite(b, 1, 4, f);
}

/* The filtered image data (filter 0 before each row, 16-bit samples
 * big-endian) as a stream of bytes, made as it is written. */
typedef struct png_stream {
    const img_job *j;
    size_t row;                      /* bytes per row, the filter byte included */
    size_t y, at;                    /* position: row, byte in row */
    uint32_t a, b;                   /* Adler-32 sums */
} png_stream;

static void png_fill(png_stream *s, unsigned char *p, size_t n)
{
    int bps = s->j->bits / 8;
    for (size_t i = 0; i < n; i++) {
        unsigned char v = 0;
        if (s->at > 0) {
            size_t m = (s->at - 1) / (size_t)bps;
            unsigned x = img_sample(s->j, s->y * (size_t)s->j->w * (size_t)s->j->c + m);
            v = (unsigned char)(bps == 2 && (s->at - 1) % 2 == 0 ? x >> 8 : x & 255);
        }
        p[i] = v;
        if (++s->at == s->row) {
            s->at = 0;
            s->y++;
        }
        s->a += v;
        if (s->a >= 65521)
            s->a -= 65521;
        s->b += s->a;
        if (s->b >= 65521)
            s->b -= 65521;
    }
}

static vlenum png_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    static const unsigned char signature[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
    static const unsigned char colour[4] = {0, 4, 2, 6}; /* grey, grey+alpha, RGB, RGBA */
    const img_job *j = misc;
    uint32_t table[256];
    for (uint32_t n = 0; n < 256; n++) {
        uint32_t c = n;
        for (int i = 0; i < 8; i++)
            c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
        table[n] = c;
    }
    unsigned char ihdr[13];
    put_be32(ihdr, (uint32_t)j->w);
    put_be32(ihdr + 4, (uint32_t)j->h);
    ihdr[8] = (unsigned char)j->bits;
    ihdr[9] = colour[j->c - 1];
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    fwrite(signature, 1, 8, f);
    png_chunk(f, table, "IHDR", ihdr, 13);

    /* one IDAT chunk per stored block; the chunks together are one zlib stream */
    unsigned char *buf = vl_malloc(2 + 5 + PNG_BLOCK + 4);
    if (!buf)
        return ERR_INSUFFICIENTMEMORY;
    png_stream s = {j, 1 + (size_t)j->w * (size_t)j->c * (size_t)(j->bits / 8), 0, 0, 1, 0};
    size_t left = s.row * (size_t)j->h;
    for (int first = 1; left > 0; first = 0) {
        size_t n = left < PNG_BLOCK ? left : PNG_BLOCK;
        unsigned char *p = buf;
        if (first) {
            *p++ = 0x78;             /* deflate, 32K window; 0x7801 % 31 == 0 */
            *p++ = 0x01;
        }
        *p++ = n == left;            /* BFINAL, BTYPE 00 (stored) */
        p[0] = (unsigned char)(n & 255);
        p[1] = (unsigned char)(n >> 8);
        p[2] = (unsigned char)(~n & 255);
        p[3] = (unsigned char)((~n >> 8) & 255);
        p += 4;
        png_fill(&s, p, n);
        p += n;
        left -= n;
        if (left == 0) {
            put_be32(p, s.b << 16 | s.a);
            p += 4;
        }
        png_chunk(f, table, "IDAT", buf, (size_t)(p - buf));
    }
    vl_free(buf);
    png_chunk(f, table, "IEND", NULL, 0);
    return ferror(f) ? vli_fail(why, ERR_FILEERROR, "write failed") : ERR_OK;
}

/* ---- through stb ---- */

#ifdef VLIB_HAVE_STB
static void stb_sink(void *ctx, void *data, int size)
{
    fwrite(data, 1, (size_t)size, ctx);
}

static vlenum stb_body(FILE *f, const void *misc, char why[VLI_WHY])
{
    const img_job *j = misc;
    int ok;
    switch (j->fmt) {
    case FMT_PNG: ok = stbi_write_png_to_func(stb_sink, f, j->w, j->h, j->c, j->pixels, j->w * j->c); break;
    case FMT_BMP: ok = stbi_write_bmp_to_func(stb_sink, f, j->w, j->h, j->c, j->pixels); break;
    case FMT_TGA: ok = stbi_write_tga_to_func(stb_sink, f, j->w, j->h, j->c, j->pixels); break;
    default: ok = stbi_write_jpg_to_func(stb_sink, f, j->w, j->h, j->c, j->pixels, JPEG_QUALITY); break;
    }
    return ok ? ERR_OK : vli_fail(why, ERR_FILEERROR, "stb_image_write failed");
}
#endif

vlenum vli_image_write(const char *path, int w, int h, int channels, int bits,
                       const void *pixels, char why[VLI_WHY])
{
    size_t n;
    if (w < 1 || h < 1 || channels < 1 || channels > 4 || (bits != 8 && bits != 16) || !pixels
        || !vl_mul_size((size_t)w * (size_t)channels, (size_t)h * (size_t)(bits / 8), &n)
        || (size_t)w * (size_t)channels * 2 + 1 > INT_MAX)
        return vli_fail(why, ERR_FILEERROR, "bad image (%d x %d, %d channels, %d bits)", w, h,
                        channels, bits);
    img_job job = {w, h, channels, bits, format_of(path), pixels};
    vli_body body;
    switch (job.fmt) {
    case FMT_PPM:
    case FMT_PGM:
        body = pnm_body;
        break;
    case FMT_PNG:
#ifdef VLIB_HAVE_STB
        body = bits == 16 ? png_body : stb_body;
#else
        body = png_body;
#endif
        break;
    default:
        if (bits == 16)
            return vli_fail(why, ERR_FILEERROR, "16-bit images are PNG, PGM or PPM: %s", path);
#ifdef VLIB_HAVE_STB
        body = stb_body;
#else
        return vli_fail(why, ERR_FILEERROR, "built without stb: cannot write %s", path);
#endif
        break;
    }
    return vli_write_atomic(path, body, &job, why);
}
