/* firmware/fw_main.c: lutra's chart on a Cortex-M with no FPU, no OS and no heap (docs/firmware.md).
 * Everything it reads is in flash: the si-fixed tables of `lutra tables emit-c` (EMITTED_H) and
 * the frame of firmware/gen_frame.c (fw_frame.h: the raster's snapped integer vertices, index
 * buffers, si-fixed's per-frame integers, the display thresholds). Per frame, integer only:
 *   1. raster (raster/fixed.h lt_rfx_draw) into the depth + visibility buffers;
 *   2. per covered pixel its Q0.30 barycentrics (lt_rfx_bary) and lt_sifx_shade_px in runs of one
 *      draw, per empty pixel lt_sifx_background_px, in chunks of FW_CHUNK pixels (a timed pass of
 *      the barycentrics alone comes first, for the figures: docs/firmware.md);
 *   3. each pixel's Q16.16 RGB to RGB565 through the thresholds (the host dump's tone map).
 * Then it writes the framebuffer (raw RGB565, the dump format of `lutra render --dump F
 * --dump-format rgb565`) to FW_DUMP through semihosting (fw_platform.c), prints the frame's timer0 ticks, and exits
 * with its status. Run under qemu with -icount shift=6: instructions ~= ticks * 40 / 64. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fw_frame.h"
#include "fw_platform.h"
#include "raster/fixed.h"
#include "raster/raster.h"
#include "render/path_tables_io.h"
#include "render/si_fixed.h"
#include EMITTED_H

#ifndef FW_DUMP
#define FW_DUMP "fw.raw"
#endif
#define FW_CHUNK 64
#define NPX (FW_W * FW_H)

/* the frame's RAM (besides the stack and the tables' view): framebuffer, depth + visibility */
static uint16_t fb[NPX];
static uint32_t depth[NPX], vdraw[NPX], vtri[NPX];

static lt_sifx_tables fx;
static struct {
    int32_t xy[2 * FW_CHUNK], tri[3 * FW_CHUNK], b[2 * FW_CHUNK], out[3 * FW_CHUNK];
    int pix[FW_CHUNK];
} ck;

#if defined(FW_HOST)
/* the host build (firmware/fw_host.c, tests/cli/test_firmware_host.sh): no board timer */
static void timer_start(void) {}
static uint32_t timer_ticks(void) { return 0; }
#define FW_TICK_NS_X64 0 /* no instruction count on the host */
#elif defined(FW_BOARD_NRF51)
/* nRF51 TIMER0 (qemu's micro:bit): 32-bit, prescaler 0 = 16 MHz, read by a capture into CC[0] */
#define FW_TICK_NS_X64 4000 /* 62.5 ns a tick, times 64 */
#define TIMER0 ((volatile uint32_t *)0x40008000u)
static void timer_start(void)
{
    TIMER0[0x504 / 4] = 0; /* MODE timer */
    TIMER0[0x508 / 4] = 3; /* BITMODE 32 */
    TIMER0[0x510 / 4] = 0; /* PRESCALER */
    TIMER0[0x00c / 4] = 1; /* CLEAR */
    TIMER0[0x000 / 4] = 1; /* START */
}
static uint32_t timer_ticks(void)
{
    TIMER0[0x040 / 4] = 1; /* CAPTURE[0] */
    return TIMER0[0x540 / 4];
}
#else
/* CMSDK APB timer0 of the MPS2 boards: counts down at 25 MHz */
#define FW_TICK_NS_X64 2560 /* 40 ns a tick, times 64 */
#define TIMER0 ((volatile uint32_t *)0x40000000u)
static void timer_start(void)
{
    TIMER0[0] = 0;
    TIMER0[2] = 0xffffffffu; /* reload */
    TIMER0[1] = 0xffffffffu; /* value */
    TIMER0[0] = 1;           /* enable */
}
static uint32_t timer_ticks(void) { return 0xffffffffu - TIMER0[1]; }
#endif

/* the dump's 8-bit sRGB code of a Q16.16 channel: the count of thresholds <= q */
static unsigned code8(int32_t q)
{
    unsigned lo = 0, hi = 255; /* largest k with fw_thr8[k] <= q (fw_thr8[0] = 0) */
    if (q < 0) q = 0;
    while (lo < hi) {
        unsigned m = (lo + hi + 1) / 2;
        if (fw_thr8[m] <= q) lo = m;
        else hi = m - 1;
    }
    return lo;
}
/* io/fb_dump.c's rgb565 from 8-bit codes: round(q (2^bits - 1) / 255) per channel */
static unsigned div255(unsigned q, unsigned m) { return (q * m + 127u) / 255u; }
static uint16_t pack565(const int32_t *rgb)
{
    return (uint16_t)(div255(code8(rgb[0]), 31) << 11 | div255(code8(rgb[1]), 63) << 5 | div255(code8(rgb[2]), 31));
}

static void flush_shade(int m, int n)
{
    lt_sifx_shade_px(&fx, m, n, fw_vert6, ck.tri, ck.b, ck.out);
    for (int i = 0; i < n; i++) fb[ck.pix[i]] = pack565(ck.out + 3 * i);
}
static void flush_bg(int n)
{
    lt_sifx_background_px(&fx, fw_cam, fw_cam + 3, fw_cam + 6, n, ck.xy, ck.out);
    for (int i = 0; i < n; i++) fb[ck.pix[i]] = pack565(ck.out + 3 * i);
}

static uint64_t frags;
static uint32_t t_raster, t_bary, t_shade; /* timer ticks at the end of each phase */
static int nshaded;

/* Timing only: the barycentrics of every covered pixel, discarded, so that the figures can split
 * the covered pixels' cost into barycentrics and shading (the shading pass computes them again). */
static volatile int32_t sink;
static void bary_alone(const lt_rfx_vert *verts)
{
    int32_t acc = 0;
    for (int p = 0; p < NPX; p++) {
        const uint32_t d = vdraw[p];
        if (d == LT_RASTER_NONE) continue;
        const fw_draw *dr = &fw_draws[d];
        const uint32_t *ix = dr->idx + 3 * (size_t)vtri[p];
        const lt_rfx_vert *v = verts + dr->vfirst;
        int32_t b[2];
        lt_rfx_bary(&v[ix[0]], &v[ix[1]], &v[ix[2]], p % FW_W, p / FW_W, b);
        acc ^= b[0] ^ b[1];
    }
    sink = acc;
}

static void render(void)
{
    const lt_rfx_vert *verts = fw_verts;
    for (int p = 0; p < NPX; p++) {
        depth[p] = LT_RASTER_DEPTH_CLEAR;
        vdraw[p] = vtri[p] = LT_RASTER_NONE;
    }
    lt_rfx_count c = {0, 0, 0, 0};
    for (int d = 0; d < FW_NDRAWS; d++) {
        const fw_draw *dr = &fw_draws[d];
        lt_rfx_draw(verts + dr->vfirst, dr->nv, dr->idx, dr->nt, dr->cull, (uint32_t)d, 0, 0, FW_W, FW_H, FW_W, depth,
                    vdraw, vtri, &c);
    }
    frags = c.fragments;
    t_raster = timer_ticks();
    bary_alone(verts);
    t_bary = timer_ticks();
    /* shading: background pixels in chunks, covered ones in runs of one draw (the order of the
     * pixels does not matter: each one's value is a function of its own inputs) */
    int nb = 0, n = 0;
    uint32_t cur = LT_RASTER_NONE;
    for (int p = 0; p < NPX; p++) {
        const uint32_t d = vdraw[p];
        const int x = p % FW_W, y = p / FW_W;
        if (d == LT_RASTER_NONE) continue;
        nshaded++;
        if (d != cur && n) {
            flush_shade((int)fw_draws[cur].material, n);
            n = 0;
        }
        cur = d;
        const fw_draw *dr = &fw_draws[d];
        const uint32_t *ix = dr->idx + 3 * (size_t)vtri[p];
        const lt_rfx_vert *v = verts + dr->vfirst;
        for (int k = 0; k < 3; k++) ck.tri[3 * n + k] = (int32_t)(dr->vfirst + ix[k]);
        lt_rfx_bary(&v[ix[0]], &v[ix[1]], &v[ix[2]], x, y, ck.b + 2 * n);
        ck.pix[n] = p;
        if (++n == FW_CHUNK) {
            flush_shade((int)dr->material, n);
            n = 0;
        }
    }
    if (n) flush_shade((int)fw_draws[cur].material, n);
    t_shade = timer_ticks();
    for (int p = 0; p < NPX; p++) {
        if (vdraw[p] != LT_RASTER_NONE) continue;
        ck.xy[2 * nb] = p % FW_W;
        ck.xy[2 * nb + 1] = p / FW_W;
        ck.pix[nb] = p;
        if (++nb == FW_CHUNK) {
            flush_bg(nb);
            nb = 0;
        }
    }
    if (nb) flush_bg(nb);
}

static void say(const char *s) { fw_puts(s); }
static void say_u(const char *label, uint64_t v)
{
    char b[24];
    int i = 23;
    b[i] = 0;
    do b[--i] = (char)('0' + v % 10); while ((v /= 10) && i > 0);
    say(label);
    say(b + i);
    say("\n");
}


int main(void)
{
    static lt_blobs bl; /* static: the stack stays small */
    bl.n = EMITTED_N;
    memcpy(bl.b, EMITTED_BLOBS, sizeof(lt_blob) * (size_t)EMITTED_N);
    char err[160];
    if (lt_sifx_view_blobs(&fx, &bl, err, sizeof err) != 0) {
        say("fw: tables: ");
        say(err);
        say("\n");
        return 1;
    }
    timer_start();
    render();
    uint32_t ticks = timer_ticks();
    say_u("fw: frame ticks ", ticks);
    /* under qemu -icount shift=6 one instruction takes 64 ns: instructions = ticks x ns / 64 */
    say_u("fw: frame instructions (-icount shift=6, without the timing-only pass) ",
          (uint64_t)(ticks - (t_bary - t_raster)) * FW_TICK_NS_X64 / 4096);
    say_u("fw: raster ticks ", t_raster);
    say_u("fw: barycentrics ticks ", t_bary - t_raster);
    say_u("fw: shade ticks ", t_shade - t_bary);
    say_u("fw: background ticks ", ticks - t_shade);
    say_u("fw: shaded pixels ", (uint64_t)nshaded);
    say_u("fw: fragments ", frags);
    say_u("fw: arena bytes ", fw_arena_used());
    say_u("fw: stack bytes ", fw_stack_used());
    int fd = fw_create(FW_DUMP);
    if (fd < 0 || fw_write(fd, fb, sizeof fb) != 0 || fw_close(fd) != 0) {
        say("fw: cannot write " FW_DUMP "\n");
        return 1;
    }
    say("fw: wrote " FW_DUMP "\n");
    return 0;
}
