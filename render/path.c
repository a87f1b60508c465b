/* render/path.c: the registry of shading paths (render/paths.def) and the generic half of
 * preparing one (render/path.h). */
#include "render/path.h"

#include <stdio.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"

#define LT_PATH_DEF(e, name, ops, dfmt) extern const lt_path_ops ops;
#include "render/paths.def"
#undef LT_PATH_DEF

static const struct {
    const char *name;
    const lt_path_ops *ops;
    lt_tab_format dfmt;
} paths[LT_PATH_COUNT] = {
#define LT_PATH_DEF(e, nm, ops, df) {nm, &ops, df},
#include "render/paths.def"
#undef LT_PATH_DEF
};

const char *lt_render_path_name(lt_render_path p) { return (unsigned)p < LT_PATH_COUNT ? paths[p].name : "?"; }

int lt_render_path_parse(const char *s)
{
    for (int i = 0; i < LT_PATH_COUNT; i++)
        if (s && strcmp(s, paths[i].name) == 0) return i;
    return -1;
}

int lt_render_path_is_si(lt_render_path p) { return (unsigned)p < LT_PATH_COUNT && (paths[p].ops->flags & LT_PATH_SI); }

lt_tab_format lt_render_path_dfmt(lt_render_path p) { return (unsigned)p < LT_PATH_COUNT ? paths[p].dfmt : LT_TAB_F32; }

const char *lt_render_path_choices(void)
{
    static char buf[256];
    if (!buf[0]) {
        size_t at = 0;
        for (int i = 0; i < LT_PATH_COUNT; i++)
            at += (size_t)snprintf(buf + at, sizeof buf - at, "%s%s", i ? "|" : "", paths[i].name);
    }
    return buf;
}

lt_path *lt_path_prepare(const lt_path_opts *o, char *err, size_t errn)
{
    if ((unsigned)o->path >= LT_PATH_COUNT) {
        if (err && errn) snprintf(err, errn, "unknown shading path %d", (int)o->path);
        return NULL;
    }
    lt_path *p = lt_calloc(1, sizeof *p);
    if (!p) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return NULL;
    }
    p->kind = o->path;
    p->ops = paths[o->path].ops;
    uint64_t t0 = lt_clock_ns();
    if (p->ops->prepare(&p->made, o, err, errn) != 0) {
        lt_free(p);
        return NULL;
    }
    p->prep_ms = lt_clock_ms_since(t0);
    return p;
}

void lt_path_release(lt_path *p)
{
    if (!p) return;
    p->ops->release(p->made.state);
    lt_free(p);
}

lt_render_path lt_path_kind(const lt_path *p) { return p->kind; }
size_t lt_path_bytes(const lt_path *p) { return p->made.bytes; }
double lt_path_prep_ms(const lt_path *p) { return p->prep_ms; }
const lt_si_tables *lt_path_si(const lt_path *p) { return p->made.si; }
int lt_path_nmat(const lt_path *p) { return p->made.nmat; }
