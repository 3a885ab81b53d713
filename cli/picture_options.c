#include "picture_options.h"

#include <math.h>
#include <unistd.h>

#include "cli.h"

void vt_cli_picture_default(vt_cli_picture *p)
{
    vt_render_opts_default(&p->ro);
    p->ca = -INFINITY;
    p->cb = INFINITY;
    long nproc = sysconf(_SC_NPROCESSORS_ONLN);
    p->jobs = nproc > 0 ? (int)nproc : 1;
}

int vt_cli_picture_option(const char *cmd, const char *usage, int c, const char *arg,
                          vt_cli_picture *p)
{
    switch (c) {
    case 's':
        if (vt_render_parse_size(arg, &p->ro.width, &p->ro.height))
            return vt_cli_usage_error(cmd, usage,
                                      "--size: '%s' is not WIDTHxHEIGHT (16..8192 each)", arg);
        return 0;
    case 'c':
        if (vt_render_parse_cycles(arg, &p->ca, &p->cb))
            return vt_cli_usage_error(cmd, usage, "--cycles: '%s' is not a:b with a < b", arg);
        return 0;
    case 'C': {
        int m = vt_render_color_parse(arg);
        if (m < 0)
            return vt_cli_usage_error(cmd, usage, "--color: '%s' is not layer, speed or spin",
                                      arg);
        p->ro.color = (vt_render_color)m;
        return 0;
    }
    case 'n':
        p->ro.chart = 0;
        return 0;
    case 'j':
        return vt_cli_int(cmd, usage, "--jobs", arg, 1, 256, &p->jobs);
    default:
        return -1;
    }
}
