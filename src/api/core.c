/*
 * core.c - the command table, the per-thread error flag (one function
 * records every error: a single breakpoint, vla_fail), the entry check,
 * and resource lookup.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "api/api.h"

const struct vla_cmdinfo vla_cmds[VLA_NCMDS] = {
#define VLA_INFO(name, scope) {#name, scope},
    VLA_COMMANDS(VLA_INFO)
#undef VLA_INFO
};

VLA_TLS vla_thread vla_tls;
vla_state vla_g;

int vla_place(void)
{
    if (vla_tls.place)
        return vla_tls.place;
    if (vla_g.object)
        return VLA_OBJECT;
    return vla_g.scene ? VLA_SCENE : VLA_TOP;
}

int vla_enter(vla_cmd cmd)
{
    if (!vla_g.live)
        return 0;   /* API.md Scopes: before vlInit, nothing, flag untouched */
    if (!(vla_cmds[cmd].scope & vla_place())) {
        static const char *const names[] = {"the top block", "a scene block", "an object block",
                                            "a field function", "a spatial transfer function",
                                            "a normal function", "a trajectory callback"};
        int p = vla_place(), i = 0;
        while (!(p & (1 << i)))
            i++;
        return vla_fail(cmd, ERR_OUTSIDESCOPE, "not allowed in %s", names[i]);
    }
    return 1;
}

int vla_fail(vla_cmd cmd, vlenum code, const char *fmt, ...)
{
    vla_tls.error = code;
    if (vla_g.debug || getenv("VL_DEBUG")) {
        va_list ap;
        va_start(ap, fmt);
        fprintf(stderr, "vlib: %s in %s: ", vlErrorString(code), vla_cmds[cmd].name);
        vfprintf(stderr, fmt, ap);
        fputc('\n', stderr);
        va_end(ap);
    }
    return 0;
}

VL_API vlenum vlError(void) { return vla_tls.error; }

VL_API const char *vlErrorString(vlenum code)
{
    switch (code) {
    case ERR_OK: return "ERR_OK";
    case ERR_BADID: return "ERR_BADID";
    case ERR_BADPARAMS: return "ERR_BADPARAMS";
    case ERR_FILEERROR: return "ERR_FILEERROR";
    case ERR_INCOMPLETE: return "ERR_INCOMPLETE";
    case ERR_INSUFFICIENTMEMORY: return "ERR_INSUFFICIENTMEMORY";
    case ERR_OUTSIDESCOPE: return "ERR_OUTSIDESCOPE";
    case ERR_PVM: return "ERR_PVM";
    default: return "unknown error code";
    }
}

void *vla_find(int kind, int id)
{
    void *p = vla_g.scene ? vls_res_find(&vla_g.scene->res, kind, id) : NULL;
    return p ? p : vls_res_find(&vla_g.top, kind, id);
}

vls_resources *vla_res_here(void) { return vla_g.scene ? &vla_g.scene->res : &vla_g.top; }
