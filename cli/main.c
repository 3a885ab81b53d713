/* vtube: one binary, git-style subcommands. */
#include <stdio.h>
#include <string.h>

#include "cli.h"

struct vt_cli_command {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *summary;
};

static const struct vt_cli_command commands[] = {
    {"run", vt_cmd_run, "simulate a vibrated pile and write run.json, series.csv, frames.vtf"},
    {"analyze", vt_cmd_analyze, "spectra, relaxation times, D(tau), Q of a run"},
    {"render", vt_cmd_render, "draw the frames of a run into PNG files"},
    {"movie", vt_cmd_movie_helper, "encode the frames of a run into a movie (MP4, WebM or GIF)"},
    {"sweep", vt_cmd_sweep, "run and analyse a grid of any run options (H, gamma, freq, mu, ...) and seeds"},
    {"figure", vt_cmd_figure, "draw the paper's figures (and more) from a sweep"},
    {"imgdiff", vt_cmd_imgdiff, "compare two PNG images pixel by pixel"},
    {"validate", vt_cmd_validate, "check the engine against analytic results"},
    {"resume", vt_cmd_resume, "continue an interrupted run from its checkpoint, bit for bit"},
    {"extend", vt_cmd_extend, "add measured cycles to a complete run, bit for bit"},
    {"export", vt_cmd_export, "convert a run's frames to extended XYZ (OVITO, ASE) or VTK (ParaView)"},
};

static const struct vt_cli_command *find(const char *name)
{
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (!strcmp(name, commands[i].name))
            return &commands[i];
    return NULL;
}

static void usage(FILE *out)
{
    fprintf(out, "usage: vtube <command> [options]\n\n"
                 "Simulate, film and analyse a vibrated granular pile (J. Lee, Subharmonic\n"
                 "Motion of Particles in a Vibrating Tube, 1998).\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  %-9s %s\n", commands[i].name, commands[i].summary);
    fprintf(out, "\n'vtube help <command>' (or 'vtube <command> --help') describes a command;\n"
                 "'vtube --version' prints the version.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return VT_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "help") && argc == 3) {
        /* `vtube help CMD` is `vtube CMD --help`, as git does it. */
        const struct vt_cli_command *c = find(argv[2]);
        if (!c) {
            fprintf(stderr, "vtube: '%s' is not a vtube command\n\n", argv[2]);
            usage(stderr);
            return VT_EXIT_USAGE;
        }
        char *help_argv[] = {argv[2], "--help", NULL};
        return vt_cli_finish(c->fn(2, help_argv));
    }
    if (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h") || !strcmp(argv[1], "help")) {
        usage(stdout);
        return vt_cli_finish(argc > 2 ? VT_EXIT_USAGE : VT_EXIT_OK);
    }
    if (!strcmp(argv[1], "--version")) {
        printf("vtube %s\n", VT_VERSION);
        return vt_cli_finish(VT_EXIT_OK);
    }
    const struct vt_cli_command *c = find(argv[1]);
    if (c)
        return vt_cli_finish(c->fn(argc - 1, argv + 1));
    fprintf(stderr, "vtube: '%s' is not a vtube command\n\n", argv[1]);
    usage(stderr);
    return VT_EXIT_USAGE;
}
