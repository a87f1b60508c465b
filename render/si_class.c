/* render/si_class.c: which kernel shades a material (render/si.h, "material classes").
 *
 * The class follows from (s, r, g, rho) through what the build baked for the material, and it is
 * read from those baked fields, not from the material, so a class can never run a lookup the
 * material lacks or skip one it has:
 *   - lobes (lt_si_build: a lobe is present where its slices are not all 0): SS where r or g > 0,
 *     MS where s > 0, D where rho > 0 and g < 1;
 *   - grey: the SS and MS slices of G and B hold exactly the codes and decode of R's (r and g the
 *     same in every channel, as for any dielectric with one F0); compared code by code once, when
 *     the tables are made or read (lt_si_classify), and cached in lt_si_mat.grey (a stale 0 only
 *     costs the two fetches it would save; a 1 reads R's slice, which every SS material has);
 *   - the direction and levels: rough materials must read L_spec the default way (--reflect taps:
 *     the centroid, the lobe's width, two taps), s = 0 ones along R from the equirect source, one
 *     level;
 *   - L_ms / L_d from the maps (the default --env-diffuse).
 * Anything else takes the general kernel, which reads all of this at run time. */
#include <string.h>

#include "render/si.h"

/* The stored code of node i of present slot `slot` (what dfetch reads: f32 nodes 0..N-1; f16 and
 * u16 one word per interval, both endpoints; u8 a 16-bit half word per interval). */
static uint32_t code(const lt_si_tables *t, const lt_si_mat *mm, int slot, int i)
{
    const int N = t->mu_res;
    const uint32_t *w = (const uint32_t *)t->d + mm->dbase;
    switch (t->dfmt) {
    case LT_TAB_F32: return w[(size_t)slot * (size_t)N + (size_t)i];
    case LT_TAB_F16:
    case LT_TAB_U16: return w[(size_t)slot * (size_t)(N - 1) + (size_t)i];
    default: {
        uint32_t v = w[(size_t)(slot / 2) * (size_t)(N - 1) + (size_t)i];
        return (slot & 1) ? v >> 16 : v & 0xffff;
    }
    }
}

/* Whether the three channels of the lobe whose first present slot is `slot` (quantities q0..q0+2)
 * are the same bits. */
static int grey_lobe(const lt_si_tables *t, const lt_si_mat *mm, int slot, int q0)
{
    const int nodes = t->dfmt == LT_TAB_F32 ? t->mu_res : t->mu_res - 1;
    for (int c = 1; c < 3; c++) {
        if (memcmp(&mm->doff[q0 + c], &mm->doff[q0], sizeof(float)) != 0 ||
            memcmp(&mm->dscale[q0 + c], &mm->dscale[q0], sizeof(float)) != 0)
            return 0;
        for (int i = 0; i < nodes; i++)
            if (code(t, mm, slot + c, i) != code(t, mm, slot, i)) return 0;
    }
    return 1;
}

int lt_si_kernel_of(const lt_si_tables *t, int m)
{
    const lt_si_mat *mm = &t->mat[m];
    const int lobes = mm->lobes;
    if (lobes < 0 || lobes > 7 || !(lobes & LT_SI_LOBE_SS)) return 0;
    if ((lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) && t->diffuse != LT_SI_DIFFUSE_MAP) return 0;
    const int ms = (lobes & LT_SI_LOBE_MS) != 0;
    int bits = (lobes & LT_SI_LOBE_D) ? LT_SIK_D : 0;
    if (mm->grey) bits |= LT_SIK_GREY;
    if (ms) { /* rough: the default lookup only */
        if (!mm->cen || mm->lw != LT_SI_LW_TAPS) return 0;
    } else { /* the mirror */
        if (mm->cen || mm->dom > 0 || mm->lvl_t > 0 || !mm->equi || !t->lspec.equi) return 0;
        bits |= LT_SIK_MIRROR;
    }
    return 1 + bits;
}

void lt_si_classify(lt_si_tables *t)
{
    for (int m = 0; m < t->nmat; m++) {
        lt_si_mat *mm = &t->mat[m];
        const int lobes = mm->lobes;
        mm->grey = t->d && t->mu_res >= 2 && (lobes & LT_SI_LOBE_SS) && grey_lobe(t, mm, 0, 0) &&
                   (!(lobes & LT_SI_LOBE_MS) || grey_lobe(t, mm, 3, 3));
    }
}

lt_si_class lt_si_kernel_class(int kern)
{
    if (kern <= 0 || kern >= LT_SI_KERNELS) return LT_SI_CLASS_GENERAL;
    const int b = kern - 1;
    if (b & LT_SIK_MIRROR) return LT_SI_CLASS_MIRROR;
    if (b & LT_SIK_D) return (b & LT_SIK_GREY) ? LT_SI_CLASS_DIELECTRIC : LT_SI_CLASS_SEMICONDUCTOR;
    return (b & LT_SIK_GREY) ? LT_SI_CLASS_DIFFUSE_FREE : LT_SI_CLASS_CONDUCTOR;
}

const char *lt_si_class_name(lt_si_class c)
{
    static const char *const names[LT_SI_CLASSES] = {"general",   "dielectric",   "semiconductor",
                                                     "conductor", "diffuse-free", "mirror"};
    return (unsigned)c < LT_SI_CLASSES ? names[c] : "general";
}
