#include "cmd_compare.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "compare.h"
#include "video_read.h"

static const char usage_text[] =
    "Usage: pendulum compare EXPECTED ACTUAL [options]\n"
    "Compares two PNG images, two videos (frame by frame) or two directories (every\n"
    ".png, .mp4, .mkv, .webm, .avi, .mov file, paired by relative path).\n"
    "  --tolerance RMS     largest RMS allowed, in 0..255 channel units (default 0: exact)\n"
    "  --max-pixels N|P%   allow at most N pixels (or P percent of them) to differ; given\n"
    "                      without --tolerance it replaces the RMS rule, with it both apply\n"
    "  --threshold T       a pixel differs when a channel changes by more than T (default 0)\n"
    "  --diff FILE         write a diff image: two images, or a video's first failing frame\n"
    "  --report DIR        write DIR/index.html and DIR/report.json with the images of\n"
    "                      every failing pair\n"
    "  --report-frames N   failing video frames shown in the report (default 3)\n"
    "  --json              print the result as JSON on stdout (the text goes to stderr)\n"
    "  -v, --verbose       list passing pairs of directories too\n"
    "  -h, --help          this text\n"
    "RMS is matplotlib's compare_images() measure: over R, G, B, and over A as well\n"
    "when either image has transparency.\n"
    "Exit status: 0 all pass, 1 some pair differs or is missing, 2 usage or unreadable input.\n";

enum {
    OPT_TOLERANCE = 256,
    OPT_MAX_PIXELS,
    OPT_THRESHOLD,
    OPT_DIFF,
    OPT_REPORT,
    OPT_REPORT_FRAMES,
    OPT_JSON,
};

static int usage_error(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("pendulum compare: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputs(" (see pendulum compare --help)\n", stderr);
    va_end(ap);
    return 2;
}

static int parse_double(const char* s, double lo, double hi, double* out)
{
    char* end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !isfinite(v) || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse_long(const char* s, long lo, long hi, long* out)
{
    char* end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end || errno || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

static int parse_max_pixels(const char* s, pdc_settings* st)
{
    size_t n = strlen(s);
    if (n > 1 && s[n - 1] == '%') {
        char buf[64];
        if (n >= sizeof buf) return -1;
        memcpy(buf, s, n - 1);
        buf[n - 1] = 0;
        double p;
        if (parse_double(buf, 0, 100, &p) < 0) return -1;
        st->max_pixels_pct = p;
        st->max_pixels = -1;
        return 0;
    }
    long v;
    if (parse_long(s, 0, LONG_MAX, &v) < 0) return -1;
    st->max_pixels = v;
    st->max_pixels_pct = -1;
    return 0;
}

static void print_pair(FILE* o, const pdc_pair* p)
{
    static const char* const tag[] = { "pass", "DIFFER", "MISSING", "EXTRA", "ERROR" };
    fprintf(o, "%-7s %s", tag[p->status], p->name);
    if (p->has_metrics) {
        fprintf(o, "  rms %.4f  max %d  pixels %ld (%.3g%%)", p->m.rms, p->m.max_diff,
                p->m.diff_pixels, p->m.diff_fraction * 100);
        if (p->kind == PDC_VIDEO)
            fprintf(o, "  frames %d/%d, %d failing", p->frames_compared, p->frames_e, p->nfail_frame);
    }
    fputc('\n', o);
    if (p->message[0]) fprintf(o, "        %s\n", p->message);
}

int pd_cmd_compare(int argc, char** argv)
{
    static const struct option longopts[] = {
        { "tolerance",     required_argument, NULL, OPT_TOLERANCE },
        { "max-pixels",    required_argument, NULL, OPT_MAX_PIXELS },
        { "threshold",     required_argument, NULL, OPT_THRESHOLD },
        { "diff",          required_argument, NULL, OPT_DIFF },
        { "report",        required_argument, NULL, OPT_REPORT },
        { "report-frames", required_argument, NULL, OPT_REPORT_FRAMES },
        { "json",          no_argument,       NULL, OPT_JSON },
        { "verbose",       no_argument,       NULL, 'v' },
        { "help",          no_argument,       NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    pdc_settings s;
    pdc_default_settings(&s);
    int json = 0, verbose = 0, tolerance_given = 0, max_pixels_given = 0;
    // 0 makes glibc's getopt start afresh: this runs more than once in one
    // process (tests call it directly).  GNU permutation lets options follow
    // the operands.
    optind = 0;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":vh", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_TOLERANCE:
            if (parse_double(optarg, 0, 255, &s.tolerance) < 0)
                return usage_error("--tolerance '%s': expected a number from 0 to 255", optarg);
            tolerance_given = 1;
            break;
        case OPT_MAX_PIXELS:
            if (parse_max_pixels(optarg, &s) < 0)
                return usage_error("--max-pixels '%s': expected a pixel count N >= 0 or a "
                                   "percentage P%% from 0 to 100", optarg);
            max_pixels_given = 1;
            break;
        case OPT_THRESHOLD: {
            long t;
            if (parse_long(optarg, 0, 255, &t) < 0)
                return usage_error("--threshold '%s': expected an integer from 0 to 255", optarg);
            s.threshold = (int)t;
            break;
        }
        case OPT_DIFF:
            s.diff_path = optarg;
            break;
        case OPT_REPORT:
            s.report_dir = optarg;
            break;
        case OPT_REPORT_FRAMES: {
            long n;
            if (parse_long(optarg, 0, 100000, &n) < 0)
                return usage_error("--report-frames '%s': expected an integer from 0 to 100000", optarg);
            s.report_frames = (int)n;
            break;
        }
        case OPT_JSON:
            json = 1;
            break;
        case 'v':
            verbose = 1;
            break;
        case 'h':
            fputs(usage_text, stdout);
            return 0;
        case ':':
            return usage_error("option '%s' needs a value", argv[optind - 1]);
        default:
            return usage_error("unknown option '%s'", argv[optind - 1]);
        }
    }
    if (argc - optind != 2) {
        if (argc - optind < 2) return usage_error("needs EXPECTED and ACTUAL");
        return usage_error("unexpected argument '%s'", argv[optind + 2]);
    }
    const char* expected = argv[optind];
    const char* actual = argv[optind + 1];
    // A pixel budget alone means "up to N pixels may change", which the
    // exact-match default RMS rule would veto.
    if (max_pixels_given && !tolerance_given) s.tolerance = -1;
    struct stat st;
    if (s.diff_path && stat(expected, &st) == 0 && S_ISDIR(st.st_mode))
        return usage_error("--diff %s: needs two images or two videos; for directories use "
                           "--report DIR", s.diff_path);

    // Our messages name the file and the cause; libav's lines would repeat them.
    pdv_log_quiet(!verbose);
    FILE* text = json ? stderr : stdout;
    pdc_result res;
    char err[512];
    int r = pdc_compare(expected, actual, &s, &res, err, sizeof err);
    int code = r < 0 ? 2 : pdc_result_exit_code(&res);
    for (int i = 0; i < res.npair; i++) {
        const pdc_pair* p = &res.pair[i];
        if (verbose || !res.directories || p->status != PDC_PASS) print_pair(text, p);
    }
    if (res.directories && r == 0)
        fprintf(text, "pendulum compare: %d pairs: %d pass, %d differ, %d unreadable; %d ignored\n",
                res.npair, res.npass, res.ndiffer, res.nerror, res.nignored);
    if (r == 0 && s.diff_path && !res.directories && res.npair == 1 && !res.pair[0].has_metrics)
        fprintf(text, "no diff image written to %s: nothing to compare pixel by pixel\n", s.diff_path);
    if (r < 0) fprintf(stderr, "pendulum compare: %s\n", err);
    else if (s.report_dir) fprintf(text, "report: %s/index.html\n", s.report_dir);
    if (json) {
        if (r < 0) {
            // Keep stdout parseable even when nothing could be compared.
            fputs("{ \"passed\": false, \"exit_code\": 2, \"error\": \"", stdout);
            for (const char* q = err; *q; q++) {
                if (*q == '"' || *q == '\\') fputc('\\', stdout);
                if ((unsigned char)*q >= 0x20) fputc(*q, stdout);
            }
            fputs("\" }\n", stdout);
        } else {
            char* txt = pdc_result_json(&res, &s);
            if (!txt) {
                fputs("pendulum compare: out of memory\n", stderr);
                code = 2;
            } else {
                fputs(txt, stdout);
                fputc('\n', stdout);
                free(txt);
            }
        }
    }
    fflush(stdout);
    pdc_result_free(&res);
    return code;
}
