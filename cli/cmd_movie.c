/* vtube movie: encode the frames of a run into a movie (in process: H.264 MP4, VP9 WebM or a
 * palette GIF, chosen by the output's extension). Part of the program vtube-movie, which vtube
 * runs for it (movie_main.c, helper_exec.c). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "picture_options.h"
#include "vt_render_movie.h"
#include "vt_render_select.h"

static const char usage[] =
    "usage: vtube movie RUN -o FILE.mp4|FILE.webm|FILE.gif [options]\n"
    "\n"
    "Encode the recorded frames of RUN (a run directory with frames.vtf, or a .vtf file) into a\n"
    "movie with the strip chart of Y(t) and the plate. The extension of FILE picks the format:\n"
    "  .mp4   H.264 (libx264), yuv420p: plays in browsers and presentation software\n"
    "  .webm  VP9 (libvpx-vp9), yuv420p: smaller, plays in browsers\n"
    "  .gif   GIF with one 256-colour palette computed from the frames: for slides and READMEs\n"
    "         (large files: keep it short and small, e.g. --size 640x360 --cycles 20:24)\n"
    "Any other extension is refused.\n"
    "\n"
    "options:\n"
    "  -o, --output FILE    the movie to write (missing folders are created; an existing FILE\n"
    "                       is replaced only with --force)\n"
    "      --force          replace an existing FILE, and allow a slow motion that shows each\n"
    "                       recorded frame more than 10 times\n"
    "      --size WxH       frame size in pixels, both even for .mp4 and .webm (1280x720)\n"
    "      --fps N          frames per second of the movie, at most 50 for .gif (30)\n"
    "      --slowmo S       slow-motion factor: screen seconds per simulated second. Default:\n"
    "                       one drive cycle lasts one second (S = f), or, when the recording has\n"
    "                       fewer frames per cycle than --fps, each recorded frame is shown once\n"
    "                       (S = f * frames-per-cycle / fps). A larger S than the recording\n"
    "                       supports repeats frames, with a warning; beyond 10 repeats of each\n"
    "                       recorded frame it is refused unless --force.\n"
    "      --cycles a:b     only frames with a <= t f <= b (drive cycles; all frames)\n"
    "      --crf Q          quality, lower is better and larger: .mp4 0..51 (20), .webm 0..63\n"
    "                       (32); not for .gif\n"
    "      --preset P       .mp4 only: libx264 preset, ultrafast .. veryslow (superfast;\n"
    "                       veryfast gives half the file size for about 15% more time)\n"
    VT_CLI_PICTURE_COMMON_HELP
    "\n"
    "The movie is written under a temporary name beside FILE and renamed when complete: a movie\n"
    "that fails or is interrupted (Ctrl-C, SIGTERM) leaves nothing. FILE is never the input.\n";

/* The options of a movie, after parsing. */
typedef struct movie_args {
    vt_cli_picture pic;
    vt_render_movie_opts mo;
    const char *out, *run;
    double slowmo;              /* 0: the default */
    int preset_given;
} movie_args;

static int parse_preset(const char *arg, movie_args *a)
{
    static const char *presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                    "medium",    "slow",      "slower",   "veryslow"};
    for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++)
        if (!strcmp(arg, presets[i])) {
            a->mo.preset = arg;
            return 0;
        }
    return vt_cli_usage_error("movie", usage,
                              "--preset: '%s' is not a libx264 preset (ultrafast .. veryslow)",
                              arg);
}

/* One option; 0 when applied, -1 after --help, a usage exit code otherwise. */
static int apply_option(int c, const char *arg, char **argv, movie_args *a)
{
    const char *cmd = "movie";
    int rc;
    switch (c) {
    case 'o':
        a->out = arg;
        return 0;
    case 'F':
        return vt_cli_int(cmd, usage, "--fps", arg, 1, 240, &a->mo.fps);
    case 'S':
        return vt_cli_double(cmd, usage, "--slowmo", arg, 1e-3, 1e6, &a->slowmo);
    case 'r':
        return vt_cli_int(cmd, usage, "--crf", arg, 0, 63, &a->mo.crf);
    case 'p':
        a->preset_given = 1;
        return parse_preset(arg, a);
    case 'h':
        fputs(usage, stdout);
        return -1;
    default:
        if ((rc = vt_cli_picture_option(cmd, usage, c, arg, &a->pic)) < 0)
            return vt_cli_bad_option(cmd, usage, c, argv);
        return rc;
    }
}

/* The format from -o's extension, and the options that depend on it. */
static int check_format(movie_args *a)
{
    const char *cmd = "movie";
    int f = vt_render_movie_format_from_path(a->out);
    if (f < 0)
        return vt_cli_usage_error(cmd, usage,
                                  "-o %s: the movie format comes from the extension, one of %s",
                                  a->out, VT_RENDER_MOVIE_EXTENSIONS);
    vt_render_movie_opts *mo = &a->mo;
    mo->format = (vt_render_movie_format)f;
    const char *name = vt_render_movie_format_name(mo->format);
    if (mo->format != VT_RENDER_MOVIE_GIF && (a->pic.ro.width % 2 || a->pic.ro.height % 2))
        return vt_cli_usage_error(cmd, usage,
                                  "--size: %dx%d is odd: %s in yuv420p needs an even width and "
                                  "height",
                                  a->pic.ro.width, a->pic.ro.height, name);
    if (mo->format == VT_RENDER_MOVIE_GIF && mo->fps > 50)
        return vt_cli_usage_error(cmd, usage,
                                  "--fps %d: a GIF takes at most 50 (its frame delays are "
                                  "hundredths of a second)",
                                  mo->fps);
    if (mo->crf > vt_render_movie_max_crf(mo->format))
        return vt_cli_usage_error(cmd, usage, "--crf %d: %s takes %s", mo->crf, name,
                                  mo->format == VT_RENDER_MOVIE_GIF ? "no --crf"
                                  : mo->format == VT_RENDER_MOVIE_WEBM ? "0..63"
                                                                       : "0..51");
    if (a->preset_given && mo->format != VT_RENDER_MOVIE_MP4)
        return vt_cli_usage_error(cmd, usage, "--preset is a libx264 setting: .mp4 only");
    return 0;
}

static int parse_args(int argc, char **argv, movie_args *a)
{
    const char *cmd = "movie";
    static const struct option longopts[] = {
        VT_CLI_PICTURE_LONGOPTS,
        {"fps", required_argument, NULL, 'F'},    {"slowmo", required_argument, NULL, 'S'},
        {"crf", required_argument, NULL, 'r'},    {"preset", required_argument, NULL, 'p'},
        {NULL, 0, NULL, 0}};
    memset(a, 0, sizeof *a);
    vt_cli_picture_default(&a->pic);
    vt_render_movie_opts_default(&a->mo);
    int rc, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, VT_CLI_PICTURE_SHORTOPTS, longopts, NULL)) != -1)
        if ((rc = apply_option(c, optarg, argv, a)))
            return rc;
    if ((rc = vt_cli_one_operand(cmd, usage, argc, argv, "RUN", &a->run)))
        return rc;
    if (!a->out)
        return vt_cli_usage_error(cmd, usage, "missing -o FILE.mp4|.webm|.gif");
    if (a->pic.ro.width < 320 || a->pic.ro.height < 180)
        return vt_cli_usage_error(cmd, usage, "--size: at least 320x180");
    return check_format(a);
}

/* More movie frames per recorded frame than this needs --force. */
#define MAX_REPEATS 10

/* Which recorded frame each movie frame shows, with the default slow motion and its notes. */
static int plan_movie(const vt_cli_picture_input *in, movie_args *a, size_t **frames,
                      size_t *count)
{
    vt_err err;
    vt_cli_err_init(&err);
    const vt_frames_header *h = vt_frames_reader_header(in->reader);
    double fpc = vt_render_frames_per_cycle(in->reader, &err);
    if (!(fpc > 0) || in->last == in->first)
        return vt_cli_failf("a movie needs at least two frames; %s has %zu in the chosen cycles",
                            a->run, in->last - in->first + 1);
    const int fps = a->mo.fps;
    if (a->slowmo == 0) {
        /* one cycle per second, unless the recording is too coarse for that */
        a->slowmo = fpc >= fps ? h->freq : h->freq * fpc / fps;
        if (fpc < fps)
            fprintf(stderr,
                    "vtube movie: the recording has %.3g frames per cycle, fewer than --fps %d: "
                    "showing each once (slow motion %.3g, one cycle lasts %.2f s; record with "
                    "--frames-per-cycle %d for one cycle per second)\n",
                    fpc, fps, a->slowmo, fpc / fps, fps);
    }
    /* movie frames per recorded frame: a soft bound before the plan's hard one */
    double shown = fps * a->slowmo / (h->freq * fpc);
    if (shown > MAX_REPEATS && !a->pic.force)
        return vt_cli_failf("--fps %d --slowmo %g shows each recorded frame %.3g times (the "
                            "recording has %.3g frames per cycle; more than %d is a slide show): "
                            "record more with --frames-per-cycle, lower --fps or --slowmo, or "
                            "pass --force",
                            fps, a->slowmo, shown, fpc, MAX_REPEATS);
    size_t repeats = 0;
    if (vt_render_movie_plan(in->reader, in->first, in->last, fps, a->slowmo, frames, count,
                             &repeats, &err) != VT_OK)
        return vt_cli_fail(&err);
    if (repeats > 0)
        fprintf(stderr,
                "vtube: warning: the recording has %.3g frames per cycle but --fps %d --slowmo %g "
                "needs %.3g: %zu of %zu movie frames repeat the previous one (record more with "
                "--frames-per-cycle, or lower --fps or --slowmo)\n",
                fpc, fps, a->slowmo, fps * a->slowmo / h->freq, repeats, *count);
    return 0;
}

static vt_status write_movie(const vt_render_job *job, const void *what, const char *out,
                             vt_err *err)
{
    return vt_render_movie(job, what, out, err);
}

int vt_cmd_movie(int argc, char **argv)
{
    movie_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? VT_EXIT_OK : rc;
    vt_cli_picture_input in;
    if ((rc = vt_cli_picture_open(&in, a.run, &a.pic)))
        return rc;
    size_t *frames = NULL, count = 0;
    double el;
    rc = VT_EXIT_FAIL;
    if (plan_movie(&in, &a, &frames, &count) || vt_cli_picture_output_file(&in, &a.pic, a.out) ||
        vt_cli_picture_scene(&in, &a.pic) ||
        vt_cli_picture_run(&in, &a.pic, frames, count, "movie", write_movie, &a.mo, a.out, &el))
        goto done;
    const vt_render_opts *ro = &a.pic.ro;
    double freq = vt_frames_reader_header(in.reader)->freq;
    if (!a.pic.quiet)
        printf("wrote %s (%s): %zu frames, %dx%d, %d fps, %.2f s; slow motion %.3g (one drive "
               "cycle lasts %.2f s); encoded in %.1f s (%.1f frames/s)\n",
               a.out, vt_render_movie_format_name(a.mo.format), count, ro->width, ro->height,
               a.mo.fps, (double)count / a.mo.fps, a.slowmo, a.slowmo / freq, el,
               el > 0 ? (double)count / el : 0.0);
    rc = vt_cli_finish(VT_EXIT_OK);
done:
    free(frames);
    vt_cli_picture_close(&in);
    return rc;
}
