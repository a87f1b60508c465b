/* render/path_tables_io.c: render/path_tables_io.h. The descriptor lists below are the whole
 * serialised form of the si tables: a field added to lt_si_tables, lt_si_mat or lt_sifx_mat joins
 * the files and the emitted C with one line here (and docs/tables-format.md's blob list). */
#include "render/path_tables_io.h"

#include <stdio.h>
#include <string.h>

#include "platform/mem.h"

_Static_assert(sizeof(int) == 4 && sizeof(float) == 4, "blobs are arrays of 4-byte words");
_Static_assert(sizeof(lt_tab_format) == 4 && sizeof(lt_lfmt) == 4, "enums are stored as i32");

/* A scalar of the tables struct: 'i' int (or a 4-byte enum), 'z' size_t (stored as u32). */
typedef struct scalar {
    const char *name;
    char kind;
    size_t off;
} scalar;

/* A per-material field: n 4-byte elements at off in the material struct. */
typedef struct field {
    const char *name;
    lt_blob_type type;
    size_t off;
    int n;
} field;

static const scalar si_scalars[] = {
    {"si.dfmt", 'i', offsetof(lt_si_tables, dfmt)},         {"si.mu_res", 'i', offsetof(lt_si_tables, mu_res)},
    {"si.nmat", 'i', offsetof(lt_si_tables, nmat)},         {"si.lobes", 'i', offsetof(lt_si_tables, lobes)},
    {"si.d_bytes", 'z', offsetof(lt_si_tables, d_bytes)},   {"si.sh_bytes", 'z', offsetof(lt_si_tables, sh_bytes)},
    {"lspec.fmt", 'i', offsetof(lt_si_tables, lspec.fmt)},  {"lspec.levels", 'i', offsetof(lt_si_tables, lspec.levels)},
    {"lspec.bytes", 'z', offsetof(lt_si_tables, lspec.bytes)}, {"si.model", 'i', offsetof(lt_si_tables, model)},
    {"si.diffuse", 'i', offsetof(lt_si_tables, diffuse)},      {"ldiff.n", 'i', offsetof(lt_si_tables, ldiff_n)},
    {"ldiff.maps", 'i', offsetof(lt_si_tables, ldiff_maps)},   {"ldiff.fmt", 'i', offsetof(lt_si_tables, ldiff.fmt)},
    {"ldiff.bytes", 'z', offsetof(lt_si_tables, ldiff.bytes)}, {"equi.w", 'i', offsetof(lt_si_tables, lspec.equi_w)},
    {"equi.h", 'i', offsetof(lt_si_tables, lspec.equi_h)},     {"equi.bytes", 'z', offsetof(lt_si_tables, lspec.equi_bytes)},
};

static const field si_mat_fields[] = {
    {"mat.sh", LT_BLOB_F32, offsetof(lt_si_mat, sh), 2 * 3 * 9},
    {"mat.doff", LT_BLOB_F32, offsetof(lt_si_mat, doff), LT_SI_Q},
    {"mat.dscale", LT_BLOB_F32, offsetof(lt_si_mat, dscale), LT_SI_Q},
    {"mat.dbase", LT_BLOB_I32, offsetof(lt_si_mat, dbase), 1},
    {"mat.lvl_off", LT_BLOB_I32, offsetof(lt_si_mat, lvl_off), 2},
    {"mat.lvl_n", LT_BLOB_I32, offsetof(lt_si_mat, lvl_n), 2},
    {"mat.lvl_t", LT_BLOB_F32, offsetof(lt_si_mat, lvl_t), 1},
    {"mat.lobes", LT_BLOB_I32, offsetof(lt_si_mat, lobes), 1},
    {"mat.dom", LT_BLOB_F32, offsetof(lt_si_mat, dom), 1},
    {"mat.dmap_off", LT_BLOB_I32, offsetof(lt_si_mat, dmap_off), 2},
    {"mat.equi", LT_BLOB_I32, offsetof(lt_si_mat, equi), 1},
    {"mat.cen", LT_BLOB_I32, offsetof(lt_si_mat, cen), 1},
    {"mat.cenw", LT_BLOB_F32, offsetof(lt_si_mat, cenw), LT_SI_CEN_N},
    {"mat.lw", LT_BLOB_I32, offsetof(lt_si_mat, lw), 1},
    {"mat.lw_s", LT_BLOB_F32, offsetof(lt_si_mat, lw_s), LT_SI_CEN_N},
    {"mat.lw_d", LT_BLOB_F32, offsetof(lt_si_mat, lw_d), LT_SI_CEN_N},
};

static const scalar fx_scalars[] = {
    {"fx.nmat", 'i', offsetof(lt_sifx_tables, nmat)},   {"fx.mu_res", 'i', offsetof(lt_sifx_tables, mu_res)},
    {"fx.lobes", 'i', offsetof(lt_sifx_tables, lobes)}, {"fx.levels", 'i', offsetof(lt_sifx_tables, levels)},
    {"fx.d_bytes", 'z', offsetof(lt_sifx_tables, d_bytes)}, {"fx.env_bytes", 'z', offsetof(lt_sifx_tables, env_bytes)},
    {"fx.sh_bytes", 'z', offsetof(lt_sifx_tables, sh_bytes)},
    {"fx.diffuse", 'i', offsetof(lt_sifx_tables, diffuse)}, {"fx.dmap_n", 'i', offsetof(lt_sifx_tables, dmap_n)},
    {"fx.denv_bytes", 'z', offsetof(lt_sifx_tables, denv_bytes)},
};

static const field fx_mat_fields[] = {
    {"fxmat.off30", LT_BLOB_I32, offsetof(lt_sifx_mat, off30), LT_SI_Q},
    {"fxmat.rng30", LT_BLOB_I32, offsetof(lt_sifx_mat, rng30), LT_SI_Q},
    {"fxmat.sh", LT_BLOB_I32, offsetof(lt_sifx_mat, sh), 2 * 3 * 9},
    {"fxmat.lvl", LT_BLOB_I32, offsetof(lt_sifx_mat, lvl), 2},
    {"fxmat.lvl_t", LT_BLOB_I32, offsetof(lt_sifx_mat, lvl_t), 1},
    {"fxmat.dom30", LT_BLOB_I32, offsetof(lt_sifx_mat, dom30), 1},
    {"fxmat.lobes", LT_BLOB_I32, offsetof(lt_sifx_mat, lobes), 1},
    {"fxmat.cen", LT_BLOB_I32, offsetof(lt_sifx_mat, cen), 1},
    {"fxmat.cenw30", LT_BLOB_I32, offsetof(lt_sifx_mat, cenw30), LT_SI_CEN_N},
};

#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int fail(char *err, size_t errn, const char *fmt, const char *a)
{
    if (err && errn) snprintf(err, errn, fmt, a);
    return -1;
}

size_t lt_blob_elem_size(lt_blob_type t) { return t == LT_BLOB_U16 ? 2 : 4; }

const char *lt_blob_type_name(lt_blob_type t)
{
    static const char *const n[] = {"u32", "i32", "f32", "u16"};
    return (unsigned)t < 4 ? n[t] : "?";
}

const lt_blob *lt_blobs_find(const lt_blobs *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->b[i].name, name) == 0) return &s->b[i];
    return NULL;
}

void lt_blobs_free(lt_blobs *s)
{
    for (int i = 0; i < s->n; i++) lt_free(s->b[i].own);
    memset(s, 0, sizeof *s);
}

static lt_blob *add(lt_blobs *s, const char *name, lt_blob_type type, uint32_t outer, uint32_t inner, const void *data)
{
    if (s->n >= LT_BLOB_MAX) return NULL;
    lt_blob *b = &s->b[s->n++];
    memset(b, 0, sizeof *b);
    snprintf(b->name, sizeof b->name, "%s", name);
    b->type = type;
    b->dims[0] = outer;
    b->dims[1] = inner;
    b->count = outer * inner;
    b->data = data;
    b->bytes = (size_t)b->count * lt_blob_elem_size(type);
    return b;
}

/* Scalars: each an owned 1-element blob. */
static int put_scalars(lt_blobs *s, const void *base, const scalar *sc, int n)
{
    for (int i = 0; i < n; i++) {
        uint32_t *v = lt_malloc(sizeof *v);
        if (!v) return -1;
        const char *p = (const char *)base + sc[i].off;
        if (sc[i].kind == 'z') {
            size_t z;
            memcpy(&z, p, sizeof z);
            if (z > UINT32_MAX) {
                lt_free(v);
                return -1;
            }
            *v = (uint32_t)z;
        } else {
            memcpy(v, p, 4);
        }
        lt_blob *b = add(s, sc[i].name, sc[i].kind == 'z' ? LT_BLOB_U32 : LT_BLOB_I32, 1, 1, v);
        if (!b) {
            lt_free(v);
            return -1;
        }
        b->own = v;
    }
    return 0;
}

static int get_scalars(void *base, const lt_blobs *in, const scalar *sc, int n, char *err, size_t errn)
{
    for (int i = 0; i < n; i++) {
        const lt_blob *b = lt_blobs_find(in, sc[i].name);
        if (!b) return fail(err, errn, "the set has no blob '%s'", sc[i].name);
        if (b->count != 1 || lt_blob_elem_size(b->type) != 4) return fail(err, errn, "blob '%s' is not one 4-byte scalar", sc[i].name);
        char *p = (char *)base + sc[i].off;
        if (sc[i].kind == 'z') {
            uint32_t v;
            memcpy(&v, b->data, 4);
            size_t z = v;
            memcpy(p, &z, sizeof z);
        } else {
            memcpy(p, b->data, 4);
        }
    }
    return 0;
}

/* Per-material fields: gathered material-major into owned blobs. */
static int put_fields(lt_blobs *s, const void *mats, size_t stride, int nmat, const field *f, int n)
{
    for (int i = 0; i < n; i++) {
        uint32_t *v = lt_malloc((size_t)(nmat > 0 ? nmat : 1) * (size_t)f[i].n * 4);
        if (!v) return -1;
        for (int m = 0; m < nmat; m++) memcpy(v + (size_t)m * f[i].n, (const char *)mats + (size_t)m * stride + f[i].off, (size_t)f[i].n * 4);
        lt_blob *b = add(s, f[i].name, f[i].type, (uint32_t)nmat, (uint32_t)f[i].n, v);
        if (!b) {
            lt_free(v);
            return -1;
        }
        b->own = v;
    }
    return 0;
}

static const lt_blob *want(const lt_blobs *in, const char *name, size_t count, int esize, char *err, size_t errn)
{
    const lt_blob *b = lt_blobs_find(in, name);
    if (!b) return fail(err, errn, "the set has no blob '%s'", name), NULL;
    if ((size_t)b->count != count || (int)lt_blob_elem_size(b->type) != esize) {
        if (err && errn) snprintf(err, errn, "blob '%s' holds %u elements of %d bytes, the code expects %zu of %d", name, (unsigned)b->count,
                                  (int)lt_blob_elem_size(b->type), count, esize);
        return NULL;
    }
    return b;
}

static int get_fields(void *mats, size_t stride, int nmat, const lt_blobs *in, const field *f, int n, char *err, size_t errn)
{
    for (int i = 0; i < n; i++) {
        const lt_blob *b = want(in, f[i].name, (size_t)nmat * (size_t)f[i].n, 4, err, errn);
        if (!b) return -1;
        for (int m = 0; m < nmat; m++)
            memcpy((char *)mats + (size_t)m * stride + f[i].off, (const uint32_t *)b->data + (size_t)m * f[i].n, (size_t)f[i].n * 4);
    }
    return 0;
}

int lt_si_to_blobs(const lt_si_tables *t, lt_blobs *out, char *err, size_t errn)
{
    memset(out, 0, sizeof *out);
    const lt_si_lmap *l = &t->lspec;
    uint32_t L = (uint32_t)l->levels;
    if (put_scalars(out, t, si_scalars, NELEM(si_scalars)) != 0 ||
        put_fields(out, t->mat, sizeof *t->mat, t->nmat, si_mat_fields, NELEM(si_mat_fields)) != 0 ||
        !add(out, "si.d", LT_BLOB_U32, (uint32_t)(t->d_bytes / 4), 1, t->d) ||
        !add(out, "lspec.off", LT_BLOB_I32, L, 1, l->off) || !add(out, "lspec.n", LT_BLOB_I32, L, 1, l->n) ||
        !add(out, "lspec.s", LT_BLOB_F32, L, 1, l->s) ||
        !add(out, "lspec.data", LT_BLOB_U32, (uint32_t)(l->bytes / 4), 1, l->data) ||
        (t->ldiff.bytes && !add(out, "ldiff.data", LT_BLOB_U32, (uint32_t)(t->ldiff.bytes / 4), 1, t->ldiff.data)) ||
        (l->equi_bytes && !add(out, "equi.data", LT_BLOB_U32, (uint32_t)(l->equi_bytes / 4), 1, l->equi))) {
        lt_blobs_free(out);
        return fail(err, errn, "%s", "out of memory (or too many blobs) listing the si tables");
    }
    return 0;
}

/* A copy with the 64 bytes of slack every kernel table carries (a SIMD gather may read a word
 * past the last element). */
static void *copy_padded(const lt_blob *b)
{
    void *p = lt_malloc_aligned(b->bytes + 64, 64);
    if (!p) return NULL;
    memset(p, 0, b->bytes + 64);
    if (b->bytes) memcpy(p, b->data, b->bytes);
    return p;
}

static size_t texel_bytes(lt_lfmt f) { return f == LT_LFMT_F32 ? 12 : f == LT_LFMT_F16 ? 8 : 4; }

/* The L_ms / L_d maps and the equirect mirror source (issue 14), each present only when the
 * build made it, bounds-checked against what the materials read. */
static int maps_from(lt_si_tables *t, const lt_blobs *in, char *err, size_t errn)
{
    const lt_blob *b;
    if (t->ldiff.bytes) {
        if ((t->ldiff.fmt != LT_LFMT_F32 && t->ldiff.fmt != LT_LFMT_F16 && t->ldiff.fmt != LT_LFMT_RGB9E5) || t->ldiff_n < 1 ||
            t->ldiff_n > 4096 || t->ldiff.bytes % 4 || !(b = want(in, "ldiff.data", t->ldiff.bytes / 4, 4, err, errn)))
            return b = NULL, fail(err, errn, "%s", "the set's L_ms / L_d maps are malformed");
        if (!(t->ldiff.data = copy_padded(b))) return fail(err, errn, "%s", "out of memory");
        const size_t n2 = (size_t)(t->ldiff_n + 2) * (size_t)(t->ldiff_n + 2), tb = texel_bytes(t->ldiff.fmt);
        for (int m = 0; m < t->nmat; m++)
            for (int j = 0; j < 2; j++)
                if ((t->mat[m].lobes & (j ? LT_SI_LOBE_D : LT_SI_LOBE_MS)) &&
                    (t->mat[m].dmap_off[j] < 0 || ((size_t)t->mat[m].dmap_off[j] + n2) * tb > t->ldiff.bytes))
                    return fail(err, errn, "%s", "a material's L_ms / L_d map lies outside the maps");
    } else if (t->diffuse == LT_SI_DIFFUSE_MAP && (t->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D))) {
        return fail(err, errn, "%s", "the set reads L_ms / L_d maps it does not hold");
    }
    if (t->lspec.equi_bytes) {
        const size_t need = (size_t)t->lspec.equi_h * ((size_t)t->lspec.equi_w + 2) * texel_bytes(t->lspec.fmt);
        if (t->lspec.equi_w < 2 || t->lspec.equi_h < 1 || t->lspec.equi_w > 65536 || t->lspec.equi_h > 65536 ||
            need != t->lspec.equi_bytes || !(b = want(in, "equi.data", t->lspec.equi_bytes / 4, 4, err, errn)))
            return fail(err, errn, "%s", "the set's equirect source is malformed");
        if (!(t->lspec.equi = copy_padded(b))) return fail(err, errn, "%s", "out of memory");
    } else {
        t->lspec.equi_w = t->lspec.equi_h = 0;
        for (int m = 0; m < t->nmat; m++) t->mat[m].equi = 0;
    }
    return 0;
}

/* The per-pixel level and taps (--reflect width|taps) stay inside L_spec's levels and near C. */
static int lw_bad(const lt_si_mat *mm, int levels)
{
    if (!mm->lw) return 0;
    if ((mm->lw != LT_SI_LW_WIDTH && mm->lw != LT_SI_LW_TAPS) || levels < 2) return 1;
    for (int i = 0; i < LT_SI_CEN_N; i++)
        if (!(mm->lw_s[i] >= 0 && mm->lw_s[i] <= 1) || !(mm->lw_d[i] >= 0 && mm->lw_d[i] <= 1)) return 1;
    return 0;
}

int lt_si_from_blobs(lt_si_tables *t, const lt_blobs *in, char *err, size_t errn)
{
    memset(t, 0, sizeof *t);
    if (get_scalars(t, in, si_scalars, NELEM(si_scalars), err, errn) != 0) goto bad;
    if (t->nmat < 1 || t->nmat > (1 << 20) || t->mu_res < 2 || t->mu_res > 4096 || (unsigned)t->dfmt >= LT_TAB_FORMATS ||
        t->lspec.levels < 1 || t->lspec.levels > LT_LMAP_MAX_LEVELS || t->d_bytes % 4 || t->lspec.bytes % 4 ||
        (t->lspec.fmt != LT_LFMT_F32 && t->lspec.fmt != LT_LFMT_F16 && t->lspec.fmt != LT_LFMT_RGB9E5)) {
        fail(err, errn, "%s", "the set's scalars are out of range");
        goto bad;
    }
    const lt_blob *d, *ld, *lo, *ln, *ls;
    const size_t L = (size_t)t->lspec.levels;
    if (!(d = want(in, "si.d", t->d_bytes / 4, 4, err, errn)) || !(ld = want(in, "lspec.data", t->lspec.bytes / 4, 4, err, errn)) ||
        !(lo = want(in, "lspec.off", L, 4, err, errn)) || !(ln = want(in, "lspec.n", L, 4, err, errn)) ||
        !(ls = want(in, "lspec.s", L, 4, err, errn)))
        goto bad;
    memcpy(t->lspec.off, lo->data, L * 4);
    {
        const size_t tb = t->lspec.fmt == LT_LFMT_F32 ? 12 : t->lspec.fmt == LT_LFMT_F16 ? 8 : 4;
        const int32_t *o = lo->data, *nn = ln->data;
        for (size_t k = 0; k < L; k++)
            if (o[k] < 0 || nn[k] < 1 || nn[k] > 65536 ||
                ((size_t)o[k] + (size_t)(nn[k] + 2) * (size_t)(nn[k] + 2)) * tb > t->lspec.bytes) {
                fail(err, errn, "%s", "an L_spec level lies outside the map");
                goto bad;
            }
    }
    memcpy(t->lspec.n, ln->data, L * 4);
    memcpy(t->lspec.s, ls->data, L * 4);
    t->mat = lt_calloc((size_t)t->nmat, sizeof *t->mat);
    t->d = copy_padded(d);
    t->lspec.data = copy_padded(ld);
    if (!t->mat || !t->d || !t->lspec.data) {
        fail(err, errn, "%s", "out of memory");
        goto bad;
    }
    if (get_fields(t->mat, sizeof *t->mat, t->nmat, in, si_mat_fields, NELEM(si_mat_fields), err, errn) != 0) goto bad;
    if (maps_from(t, in, err, errn) != 0) goto bad;
    /* every offset the kernels follow stays inside the arrays */
    for (int m = 0; m < t->nmat; m++) {
        const lt_si_mat *mm = &t->mat[m];
        int nq = 0;
        for (int q = 0; q < LT_SI_Q; q++) nq += (mm->lobes >> (q / 3)) & 1;
        const size_t N = (size_t)t->mu_res,
                     words = t->dfmt == LT_TAB_F32 ? (size_t)nq * N : t->dfmt == LT_TAB_U8 ? (size_t)((nq + 1) / 2) * (N - 1) : (size_t)nq * (N - 1);
        if (mm->lobes < 0 || mm->lobes > 7 || mm->dbase < 0 || ((size_t)mm->dbase + words) * 4 > t->d_bytes) {
            fail(err, errn, "%s", "a material's slices lie outside the D array");
            goto bad;
        }
        const size_t tb = t->lspec.fmt == LT_LFMT_F32 ? 12 : t->lspec.fmt == LT_LFMT_F16 ? 8 : 4;
        for (int j = 0; j < 2; j++) {
            size_t end = (size_t)mm->lvl_off[j] + (size_t)(mm->lvl_n[j] + 2) * (size_t)(mm->lvl_n[j] + 2);
            if (mm->lvl_off[j] < 0 || mm->lvl_n[j] < 1 || end * tb > t->lspec.bytes) {
                fail(err, errn, "%s", "a material's L_spec level lies outside the map");
                goto bad;
            }
        }
        if (lw_bad(mm, t->lspec.levels)) {
            fail(err, errn, "%s", "a material's lobe-width table is out of range");
            goto bad;
        }
    }
    lt_si_classify(t); /* the kernels are derived, never read from the file */
    return 0;
bad:
    lt_si_free(t);
    return -1;
}

int lt_sifx_to_blobs(const lt_sifx_tables *t, lt_blobs *out, char *err, size_t errn)
{
    memset(out, 0, sizeof *out);
    int32_t *lvl_off = lt_malloc(sizeof(int32_t) * LT_LMAP_MAX_LEVELS), *doff = lt_malloc((size_t)(t->nmat > 0 ? t->nmat : 1) * LT_SI_Q * 4);
    if (!lvl_off || !doff) goto oom;
    for (int k = 0; k < t->levels; k++) lvl_off[k] = (int32_t)(t->lvl[k].texels - t->env) / 4;
    for (int m = 0; m < t->nmat; m++)
        for (int q = 0; q < LT_SI_Q; q++) doff[m * LT_SI_Q + q] = t->mat[m].d[q].data ? (int32_t)(t->mat[m].d[q].data - t->d) : -1;
    lt_blob *b;
    if (put_scalars(out, t, fx_scalars, NELEM(fx_scalars)) != 0 ||
        put_fields(out, t->mat, sizeof *t->mat, t->nmat, fx_mat_fields, NELEM(fx_mat_fields)) != 0)
        goto oom;
    if (!(b = add(out, "fxmat.d_off", LT_BLOB_I32, (uint32_t)t->nmat, LT_SI_Q, doff))) goto oom;
    b->own = doff, doff = NULL;
    if (!(b = add(out, "fx.lvl_off", LT_BLOB_I32, (uint32_t)t->levels, 1, lvl_off))) goto oom;
    b->own = lvl_off, lvl_off = NULL;
    if (!add(out, "fx.lvl_n", LT_BLOB_I32, (uint32_t)t->levels, 1, t->lvl_n) ||
        !add(out, "fx.d", LT_BLOB_U16, (uint32_t)(t->d_bytes / 2), 1, t->d) ||
        !add(out, "fx.env", LT_BLOB_U16, (uint32_t)(t->env_bytes / 2), 1, t->env) ||
        (t->denv_bytes && !add(out, "fx.denv", LT_BLOB_U16, (uint32_t)(t->denv_bytes / 2), 1, t->denv)))
        goto oom;
    if (t->denv_bytes) { /* the maps each material reads, as texel offsets into fx.denv */
        int32_t *mo = lt_malloc((size_t)(t->nmat > 0 ? t->nmat : 1) * 2 * 4);
        if (!mo) goto oom;
        for (int m = 0; m < t->nmat; m++)
            for (int j = 0; j < 2; j++) mo[2 * m + j] = t->mat[m].dmap[j].texels ? (int32_t)((t->mat[m].dmap[j].texels - t->denv) / 4) : -1;
        if (!(b = add(out, "fxmat.dmap_off", LT_BLOB_I32, (uint32_t)t->nmat, 2, mo))) {
            lt_free(mo);
            goto oom;
        }
        b->own = mo;
    }
    return 0;
oom:
    lt_free(lvl_off);
    lt_free(doff);
    lt_blobs_free(out);
    return fail(err, errn, "%s", "out of memory (or too many blobs) listing the si-fixed tables");
}

void lt_sifx_release_view(lt_sifx_tables *fx)
{
    lt_free(fx->mat);
    memset(fx, 0, sizeof *fx);
}

int lt_sifx_view_blobs(lt_sifx_tables *fx, const lt_blobs *in, char *err, size_t errn)
{
    memset(fx, 0, sizeof *fx);
    if (get_scalars(fx, in, fx_scalars, NELEM(fx_scalars), err, errn) != 0) return -1;
    if (fx->nmat < 1 || fx->nmat > (1 << 20) || fx->mu_res < 2 || fx->mu_res > 4096 || fx->levels < 1 ||
        fx->levels > LT_LMAP_MAX_LEVELS || fx->d_bytes % 2 || fx->env_bytes % 8)
        return fail(err, errn, "%s", "the set's si-fixed scalars are out of range");
    const lt_blob *d, *e, *lo, *ln, *doff;
    const int N = fx->mu_res, L = fx->levels;
    if (!(d = want(in, "fx.d", fx->d_bytes / 2, 2, err, errn)) || !(e = want(in, "fx.env", fx->env_bytes / 2, 2, err, errn)) ||
        !(lo = want(in, "fx.lvl_off", (size_t)L, 4, err, errn)) || !(ln = want(in, "fx.lvl_n", (size_t)L, 4, err, errn)) ||
        !(doff = want(in, "fxmat.d_off", (size_t)fx->nmat * LT_SI_Q, 4, err, errn)))
        return -1;
    fx->mat = lt_calloc((size_t)fx->nmat, sizeof *fx->mat);
    if (!fx->mat) return fail(err, errn, "%s", "out of memory");
    if (get_fields(fx->mat, sizeof *fx->mat, fx->nmat, in, fx_mat_fields, NELEM(fx_mat_fields), err, errn) != 0) goto bad;
    fx->d = (uint16_t *)(uintptr_t)d->data; /* never written: the kernels read through const */
    fx->env = (uint16_t *)(uintptr_t)e->data;
    if (fx->denv_bytes) {
        const lt_blob *de, *mo;
        if (fx->denv_bytes % 8 || fx->dmap_n < 1 || fx->dmap_n > 4096 || !(de = want(in, "fx.denv", fx->denv_bytes / 2, 2, err, errn)) ||
            !(mo = want(in, "fxmat.dmap_off", (size_t)fx->nmat * 2, 4, err, errn))) {
            fail(err, errn, "%s", "the set's si-fixed L_ms / L_d maps are malformed");
            goto bad;
        }
        fx->denv = (uint16_t *)(uintptr_t)de->data;
        const int32_t *mof = mo->data;
        const size_t n2 = (size_t)(fx->dmap_n + 2) * (size_t)(fx->dmap_n + 2);
        for (int m = 0; m < fx->nmat; m++)
            for (int j = 0; j < 2; j++) {
                lt_fx_hdrmap *h = &fx->mat[m].dmap[j];
                if (mof[2 * m + j] < 0) continue;
                if ((size_t)mof[2 * m + j] + n2 > fx->denv_bytes / 8) {
                    fail(err, errn, "%s", "a material's si-fixed L_ms / L_d map lies outside the maps");
                    goto bad;
                }
                h->texels = fx->denv + 4 * (size_t)mof[2 * m + j];
                h->w = h->h = h->stride = fx->dmap_n + 2;
            }
    } else if (fx->diffuse == LT_SI_DIFFUSE_MAP && (fx->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D))) {
        fail(err, errn, "%s", "the set reads si-fixed L_ms / L_d maps it does not hold");
        goto bad;
    }
    const int32_t *lof = lo->data, *lns = ln->data, *dof = doff->data;
    const size_t envt = fx->env_bytes / 8;
    for (int k = 0; k < L; k++) {
        size_t n2 = (size_t)(lns[k] + 2) * (size_t)(lns[k] + 2);
        if (lof[k] < 0 || lns[k] < 1 || (size_t)lof[k] + n2 > envt) {
            fail(err, errn, "%s", "an L_spec level lies outside the environment array");
            goto bad;
        }
        fx->lvl[k].texels = fx->env + 4 * (size_t)lof[k];
        fx->lvl[k].w = fx->lvl[k].h = fx->lvl[k].stride = lns[k] + 2;
        fx->lvl_n[k] = lns[k];
    }
    for (int m = 0; m < fx->nmat; m++) {
        lt_sifx_mat *fm = &fx->mat[m];
        for (int j = 0; j < 2; j++)
            if (fm->lvl[j] < 0 || fm->lvl[j] >= L) {
                fail(err, errn, "%s", "a material reads an L_spec level the set does not have");
                goto bad;
            }
        for (int q = 0; q < LT_SI_Q; q++) {
            int32_t o = dof[m * LT_SI_Q + q];
            if (o < 0) continue;
            int32_t res = N;
            if ((size_t)o + (size_t)N > fx->d_bytes / 2 || lt_fx_lut_init(&fm->d[q], fx->d + o, 1, &res, NULL) != 0) {
                fail(err, errn, "%s", "a material's slice lies outside the D array");
                goto bad;
            }
        }
    }
    return 0;
bad:
    lt_sifx_release_view(fx);
    return -1;
}

int lt_sifx_prune_levels(lt_sifx_tables *out, const lt_sifx_tables *in, char *err, size_t errn)
{
    *out = *in;
    out->mat = NULL, out->d = NULL, out->env = NULL, out->denv = NULL;
    int used[LT_LMAP_MAX_LEVELS] = {1}, map[LT_LMAP_MAX_LEVELS];
    /* the second level is sampled only when its weight is not 0 (si_fixed_px.nofp.c: `two`) */
    for (int m = 0; m < in->nmat; m++)
        if (in->mat[m].lobes & LT_SI_LOBE_SS) used[in->mat[m].lvl[0]] = used[in->mat[m].lvl[in->mat[m].lvl_t > 0]] = 1;
    size_t texels = 0;
    int L = 0;
    for (int k = 0; k < in->levels; k++) {
        map[k] = used[k] ? L++ : 0;
        if (used[k]) texels += (size_t)(in->lvl_n[k] + 2) * (size_t)(in->lvl_n[k] + 2);
    }
    out->mat = lt_malloc((size_t)in->nmat * sizeof *out->mat);
    out->d = lt_malloc_aligned(in->d_bytes + 64, 64);
    out->env = lt_malloc_aligned(texels * 8 + 64, 64);
    if (in->denv_bytes && (out->denv = lt_malloc_aligned(in->denv_bytes + 64, 64))) {
        memcpy(out->denv, in->denv, in->denv_bytes);
        memset((char *)out->denv + in->denv_bytes, 0, 64);
    }
    if (!out->mat || !out->d || !out->env || (in->denv_bytes && !out->denv)) {
        lt_sifx_free(out);
        return fail(err, errn, "%s", "out of memory pruning the L_spec levels");
    }
    memset((char *)out->d + in->d_bytes, 0, 64);
    memset((char *)out->env + texels * 8, 0, 64);
    memcpy(out->d, in->d, in->d_bytes);
    memcpy(out->mat, in->mat, (size_t)in->nmat * sizeof *out->mat);
    size_t at = 0;
    for (int k = 0; k < in->levels; k++) {
        if (!used[k]) continue;
        size_t n2 = (size_t)(in->lvl_n[k] + 2) * (size_t)(in->lvl_n[k] + 2);
        memcpy(out->env + 4 * at, in->lvl[k].texels, n2 * 8);
        out->lvl[map[k]] = in->lvl[k];
        out->lvl[map[k]].texels = out->env + 4 * at;
        out->lvl_n[map[k]] = in->lvl_n[k];
        at += n2;
    }
    for (int k = L; k < LT_LMAP_MAX_LEVELS; k++) memset(&out->lvl[k], 0, sizeof out->lvl[k]), out->lvl_n[k] = 0;
    out->levels = L;
    out->env_bytes = texels * 8;
    for (int m = 0; m < in->nmat; m++) {
        lt_sifx_mat *fm = &out->mat[m];
        if (fm->lvl_t == 0) fm->lvl[1] = fm->lvl[0];
        if (!(fm->lobes & LT_SI_LOBE_SS)) fm->lvl[0] = fm->lvl[1] = 0; /* not read */
        for (int j = 0; j < 2; j++) fm->lvl[j] = map[fm->lvl[j]];
        for (int q = 0; q < LT_SI_Q; q++) /* the slices now point into out->d */
            if (fm->d[q].data) fm->d[q].data = out->d + (fm->d[q].data - in->d);
        for (int j = 0; j < 2; j++) /* and the diffuse maps into out->denv */
            if (fm->dmap[j].texels && out->denv) fm->dmap[j].texels = out->denv + (fm->dmap[j].texels - in->denv);
    }
    return 0;
}
