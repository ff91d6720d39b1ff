#include "cli/cmd_compare.h"
#include "cli/cli.h"
#include "cli/cmd_compare_calibrate.h"
#include "pd_error.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "compare/compare.h"
#include "compare/compare_manifest.h"
#include "compare/compare_data.h"
#include "compare/compare_env.h"

static const char usage_text[] =
    "Usage: pendulum compare EXPECTED ACTUAL [options]\n"
    "       pendulum compare --hashes LIB.json ACTUAL [options]\n"
    "       pendulum compare --calibrate EXPECTED ACTUAL... -o FILE [--factor F] [--flaky]\n"
    "       pendulum compare --flaky EXPECTED ACTUAL ACTUAL... [options]\n"
    "       pendulum compare --env A B\n"
    "Compares two PNG images, SVG or PDF files (rasterized; each PDF page a pair), two\n"
    "videos (frame by frame), two CSV, NPZ or JSON files (as numbers) or two\n"
    "directories (every .png, .svg, .pdf, .mp4, .mkv, .webm, .avi, .mov, .gif, .apng,\n"
    ".csv, .npz, .json file, paired by relative path).  In directories a file missing\n"
    "in ACTUAL fails; a file only in ACTUAL is new and fails only with --strict.\n"
    "A PNG with an acTL chunk (APNG) is a video.  Video frames that differ or do not\n"
    "count alike are aligned: a dropped, duplicated, inserted or offset frame is named,\n"
    "then the aligned frames are compared.\n"
    "Rules:\n"
    "  --tolerance RMS     largest RMS allowed, in 0..255 channel units (default 0: exact)\n"
    "  --max-pixels N|P%   allow at most N pixels (or P percent of them) to differ; given\n"
    "                      without --tolerance it replaces the RMS rule, with it both apply\n"
    "  --threshold T       a pixel differs when a channel changes by more than T (default 0)\n"
    "  --ignore-aa         antialiased edge pixels (pixelmatch's test) count as equal: a\n"
    "                      rasterizer's one-pixel edge shift passes, a moved line does not\n"
    "  --mask MASK.png     exclude MASK's non-black opaque pixels (same size as the images)\n"
    "  --color-threshold T  pixelmatch's test: a pixel differs when its colour distance\n"
    "                      exceeds T (0..1; pixelmatch's default is 0.1), in place of\n"
    "                      --threshold; without --tolerance the rule is --max-pixels\n"
    "                      (default 0), as pixelmatch counts mismatched pixels\n"
    "  --color-metric oklab|yiq  the distance: oklab (default; pixelmatch 8.0: OKLab\n"
    "                      lightness Lr and HyAB) or yiq (pixelmatch up to 7.2)\n"
    "  --composite[=COLOR] compare RGBA composited over COLOR (white, black, #RRGGBB;\n"
    "                      default white) as pixelmatch and odiff show it: differences\n"
    "                      in invisible bytes of transparent pixels vanish\n"
    "  --png-trns apply|matplotlib  a PNG's transparency chunk (tRNS): applied\n"
    "                      (default: the PNG spec, pixelmatch, odiff; an optimised\n"
    "                      palette baseline equals its RGBA original) or ignored, as\n"
    "                      matplotlib's compare_images() reads it\n"
    "  --min-ssim S        fail when SSIM (ffmpeg's ssim filter, on luma) is below S\n"
    "  --max-region N      fail when the largest 8-connected region of differing\n"
    "                      pixels has more than N pixels (scattered noise passes)\n"
    "  --manifest FILE     per-file rules (default EXPECTED/tolerances for directories):\n"
    "                      lines 'GLOB RMS|- [N|P%|-] [threshold=T] [aa=0|1]\n"
    "                      [mask=X,Y,W,H]... [color=T] [metric=oklab|yiq]\n"
    "                      [composite=0|1|COLOR] [trns=apply|matplotlib] [ssim=S]\n"
    "                      [region=N] [reason]', first match wins\n"
    "  --no-manifest       ignore EXPECTED/tolerances\n"
    "  --strict            new files (only in ACTUAL) fail too\n"
    "  --dpi D             rasterize SVG and PDF at D dots per inch (default 96)\n"
    "  --max-image-pixels N  refuse images, pages and frames over N pixels (default 67108864)\n"
    "  --max-video-pixels N  refuse a pair of videos (GIF, APNG too) past N decoded pixels\n"
    "                      in all, each pass (default 4294967296)\n"
    "Numbers (CSV with a header, NPZ, JSON; per column or JSON key path):\n"
    "  --abs A, --rel R    a value passes when |actual - expected| <= A or <= R*|expected|\n"
    "                      (default 0, 0); integers and text exact unless a rule names them;\n"
    "                      manifest lines 'GLOB [columns=G,..|keys=G,..] [abs=A] [rel=R]\n"
    "                      [ignore=1] [key=C,..] [reason]', first match per column wins\n"
    "  --key COL[,COL...]  pair rows by these columns (default t, else run, else row index)\n"
    "  --interpolate       compare a different sample grid on the union of the times\n"
    "Calibration:\n"
    "  --calibrate         EXPECTED ACTUAL...: write a manifest whose tolerances are the\n"
    "                      largest differences seen x --factor F (default 2)\n"
    "  -o, --output FILE   the manifest --calibrate writes\n"
    "  --flaky             list files whose verdict changes between the ACTUAL runs\n"
    "  -j, --jobs N        directories: decode N pairs of PNG files at once (default 1); the\n"
    "                      output is the same, byte for byte, in the same order\n"
    "Baselines and hashes:\n"
    "  --update            copy new and failing ACTUAL files into EXPECTED (and say which)\n"
    "  --generate DIR      copy every compared ACTUAL file into DIR (a fresh baseline set)\n"
    "  --hashes LIB.json   pass PNGs whose decoded pixels' SHA-256 is LIB's for their path;\n"
    "                      others are compared with EXPECTED's image where there is one\n"
    "  --write-hashes LIB.json  write the SHA-256 of every ACTUAL PNG's decoded pixels\n"
    "  --only GLOB         with --update / --generate: copy only the pairs GLOB matches\n"
    "                      (repeatable; '*' also matches '/'); the HTML report shows\n"
    "                      each failing pair's accepting command\n"
    "Environment (the stack a run records in summary.json):\n"
    "  --update and --generate store ACTUAL's fingerprint as environment.json beside the\n"
    "  baselines; when a pair fails and it differs from EXPECTED/environment.json, every\n"
    "  report names the components that changed\n"
    "  --env A B           print only the difference of two fingerprints (run directories,\n"
    "                      summary.json or environment files); exit 1 if they differ\n"
    "Output:\n"
    "  --diff FILE         write a diff image: two images, or a video's first failing frame\n"
    "  --report DIR        write DIR/index.html (every pair, failing first, sortable) and\n"
    "                      DIR/report.json with the images of every failing pair\n"
    "  --report-frames N   worst failing video frames shown in the report (default 3)\n"
    "  --junit FILE        write JUnit XML: one testcase per pair\n"
    "  --json              print the result as JSON on stdout (the text goes to stderr)\n"
    "  --format github     also print a GitHub Actions annotation per failing pair\n"
    "                      (::error file=...,title=...::message), where the text goes\n"
    "  -v, --verbose       list passing pairs of directories too\n"
    "  -h, --help          this text\n"
    "RMS is matplotlib's compare_images() measure over R, G, B, and over A as well\n"
    "when either image has transparency, on the 0..255 scale.  Two differences: 16-bit\n"
    "PNGs are compared at 16 bits (differences / 257; matplotlib cuts 16-bit RGB to its\n"
    "high bytes and clips 16-bit grey at 255), and grey+alpha keeps its alpha\n"
    "(matplotlib drops it).\n"
    "Exit status: 0 all pass, 1 some pair differs or is missing (or new, with --strict),\n"
    "2 usage, unreadable input or an output that cannot be written.\n";

enum {
    OPT_TOLERANCE = 256,
    OPT_MAX_PIXELS,
    OPT_THRESHOLD,
    OPT_DIFF,
    OPT_REPORT,
    OPT_REPORT_FRAMES,
    OPT_JSON,
    OPT_STRICT,
    OPT_MANIFEST,
    OPT_NO_MANIFEST,
    OPT_MASK,
    OPT_IGNORE_AA,
    OPT_DPI,
    OPT_MAX_IMAGE_PIXELS,
    OPT_MAX_VIDEO_PIXELS,
    OPT_UPDATE,
    OPT_GENERATE,
    OPT_HASHES,
    OPT_WRITE_HASHES,
    OPT_JUNIT,
    OPT_COLOR_THRESHOLD,
    OPT_COLOR_METRIC,
    OPT_COMPOSITE,
    OPT_PNG_TRNS,
    OPT_MIN_SSIM,
    OPT_MAX_REGION,
    OPT_ABS,           // numbers (issue 21)
    OPT_REL,
    OPT_KEY,
    OPT_INTERPOLATE,
    OPT_CALIBRATE,
    OPT_FACTOR,
    OPT_FLAKY,
    OPT_ONLY,
    OPT_FORMAT,
    OPT_ENV,
};

/* s as a JSON string (valid UTF-8), or null. */
static void put_json_string(FILE* o, const char* s)
{
    if (!s) {
        fputs("null", o);
        return;
    }
    char* c = pdc_utf8_clean(s);
    fputc('"', o);
    for (const unsigned char* q = (const unsigned char*)(c ? c : ""); *q; q++) {
        if (*q == '"' || *q == '\\') fprintf(o, "\\%c", *q);
        else if (*q < 0x20) fprintf(o, "\\u%04x", *q);
        else fputc(*q, o);
    }
    fputc('"', o);
    free(c);
}

/* `pendulum compare --env A B`: the difference of two fingerprints alone. */
static int env_only(pd_cli* cli, const char* a, const char* b, int json)
{
    pdc_env ea, eb;
    char err[512];
    if (pdc_env_load(a, &ea, err, sizeof err) < 0) {
        pd_cli_textf(stderr, "pendulum compare: --env: %s\n", err);
        return 2;
    }
    if (pdc_env_load(b, &eb, err, sizeof err) < 0) {
        pd_cli_textf(stderr, "pendulum compare: --env: %s\n", err);
        pdc_env_free(&ea);
        return 2;
    }
    pdc_env_change* ch = NULL;
    int n = 0, code = pdc_env_diff(&ea, &eb, &ch, &n) < 0 ? pd_cli_fail(cli, PD_ERR_NOMEM, NULL) : 0;
    if (code == 0) {
        if (json) {
            fputs("{ \"expected\": ", stdout);
            put_json_string(stdout, ea.source);
            fputs(", \"actual\": ", stdout);
            put_json_string(stdout, eb.source);
            fputs(", \"changed\": [", stdout);
            for (int i = 0; i < n; i++) {
                fputs(i ? ", { \"component\": " : " { \"component\": ", stdout);
                put_json_string(stdout, ch[i].component);
                fputs(", \"expected\": ", stdout);
                put_json_string(stdout, ch[i].expected);
                fputs(", \"actual\": ", stdout);
                put_json_string(stdout, ch[i].actual);
                fputs(" }", stdout);
            }
            fputs(n ? " ] }\n" : "] }\n", stdout);
        } else {
            for (int i = 0; i < n; i++)
                pd_cli_textf(stdout, "%s %s -> %s\n", ch[i].component,
                             ch[i].expected ? ch[i].expected : "(absent)", ch[i].actual ? ch[i].actual : "(absent)");
            pd_cli_textf(stdout, "pendulum compare --env: %d of %d components differ (%s -> %s)\n", n,
                         ea.n > eb.n ? ea.n : eb.n, ea.source, eb.source);
        }
        code = n ? 1 : 0;
    }
    pdc_env_changes_free(ch, n);
    pdc_env_free(&ea);
    pdc_env_free(&eb);
    if (pd_cli_check_stdout(cli)) code = PD_EXIT_OUTPUT;
    return code;
}

enum {
    PD_COMPARE_MAX_ONLY = 256,        // --only globs in one command
    PD_COMPARE_MAX_RULE_OPTS = 32,    // rule options repeated in an accepting command
};

static int usage_error(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char* fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("pendulum compare: ", stderr);
    pd_cli_vtextf(stderr, fmt, ap);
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

/* A data pair's failing columns, one line each (issue 21). */
static void print_data_columns(FILE* o, const pdc_pair* p)
{
    if (!p->data) return;
    char line[1024];
    for (int i = 0; i < p->data->ncol; i++) {
        const pdc_col_result* c = &p->data->col[i];
        if (!c->nfail) continue;
        pdc_data_col_line(p->data, c, line, sizeof line);
        pd_cli_textf(o, "        %s\n", line);
    }
}

static void print_pair(FILE* o, const pdc_pair* p)
{
    static const char* const tag[] = { "pass", "DIFFER", "MISSING", "new", "ERROR" };
    pd_cli_textf(o, "%-7s %s", tag[p->status], p->name);
    if (p->has_metrics) {
        fprintf(o, "  rms %.4f  max %d  pixels %ld (%.3g%%)", p->m.rms, p->m.max_diff,
                p->m.diff_pixels, p->m.diff_fraction * 100);
        if (p->kind == PDC_VIDEO)
            fprintf(o, "  frames %d/%d, %d failing", p->frames_compared, p->frames_e, p->nfail_frame);
        if (p->kind == PDC_VIDEO && p->ssim_min_frame >= 0)
            fprintf(o, "  ssim %.6f (frame %d)", p->ssim_min, p->ssim_min_frame);
        else if (p->kind != PDC_VIDEO)
            fprintf(o, "  ssim %.6f", p->m.ssim);
        if (p->m.regions)
            fprintf(o, "  regions %d, largest %ld px at %d,%d-%d,%d", p->m.regions, p->m.region_area,
                    p->m.region_box[0], p->m.region_box[1], p->m.region_box[2], p->m.region_box[3]);
    }
    fputc('\n', o);
    if (p->message[0]) pd_cli_textf(o, "        %s\n", p->message);
    if (p->warning[0]) pd_cli_textf(o, "        warning: %s\n", p->warning);
    print_data_columns(o, p);
}

int pd_cmd_compare(pd_cli* cli, int argc, char** argv)
{
    static const struct option longopts[] = {
        { "tolerance",     required_argument, NULL, OPT_TOLERANCE },
        { "max-pixels",    required_argument, NULL, OPT_MAX_PIXELS },
        { "threshold",     required_argument, NULL, OPT_THRESHOLD },
        { "diff",          required_argument, NULL, OPT_DIFF },
        { "report",        required_argument, NULL, OPT_REPORT },
        { "report-frames", required_argument, NULL, OPT_REPORT_FRAMES },
        { "json",          no_argument,       NULL, OPT_JSON },
        { "strict",        no_argument,       NULL, OPT_STRICT },
        { "manifest",      required_argument, NULL, OPT_MANIFEST },
        { "no-manifest",   no_argument,       NULL, OPT_NO_MANIFEST },
        { "mask",          required_argument, NULL, OPT_MASK },
        { "ignore-aa",     no_argument,       NULL, OPT_IGNORE_AA },
        { "dpi",           required_argument, NULL, OPT_DPI },
        { "max-image-pixels", required_argument, NULL, OPT_MAX_IMAGE_PIXELS },
        { "max-video-pixels", required_argument, NULL, OPT_MAX_VIDEO_PIXELS },
        { "update",        no_argument,       NULL, OPT_UPDATE },
        { "generate",      required_argument, NULL, OPT_GENERATE },
        { "hashes",        required_argument, NULL, OPT_HASHES },
        { "write-hashes",  required_argument, NULL, OPT_WRITE_HASHES },
        { "junit",         required_argument, NULL, OPT_JUNIT },
        { "color-threshold", required_argument, NULL, OPT_COLOR_THRESHOLD },
        { "color-metric",  required_argument, NULL, OPT_COLOR_METRIC },
        { "composite",     optional_argument, NULL, OPT_COMPOSITE },
        { "png-trns",      required_argument, NULL, OPT_PNG_TRNS },
        { "min-ssim",      required_argument, NULL, OPT_MIN_SSIM },
        { "max-region",    required_argument, NULL, OPT_MAX_REGION },
        { "abs",           required_argument, NULL, OPT_ABS },
        { "rel",           required_argument, NULL, OPT_REL },
        { "key",           required_argument, NULL, OPT_KEY },
        { "interpolate",   no_argument,       NULL, OPT_INTERPOLATE },
        { "calibrate",     no_argument,       NULL, OPT_CALIBRATE },
        { "factor",        required_argument, NULL, OPT_FACTOR },
        { "flaky",         no_argument,       NULL, OPT_FLAKY },
        { "output",        required_argument, NULL, 'o' },
        { "jobs",          required_argument, NULL, 'j' },
        { "only",          required_argument, NULL, OPT_ONLY },
        { "format",        required_argument, NULL, OPT_FORMAT },
        { "env",           no_argument,       NULL, OPT_ENV },
        { "verbose",       no_argument,       NULL, 'v' },
        { "help",          no_argument,       NULL, 'h' },
        { NULL, 0, NULL, 0 },
    };
    pdc_settings s;
    pdc_default_settings(&s);
    int json = 0, verbose = 0, tolerance_given = 0, max_pixels_given = 0, github = 0, env_mode = 0, rule_given = 0;
    int calibrate = 0, flaky = 0;
    double factor = 2;
    const char* output = NULL;
    // --only's globs, and the options an accepting command must repeat (the
    // rules: the same pairs fail), in argv order.
    const char* only[PD_COMPARE_MAX_ONLY];
    int nonly = 0;
    const char* rules[2 * PD_COMPARE_MAX_RULE_OPTS];
    int nrules = 0;
    // 0 makes glibc's getopt start afresh: this runs more than once in one
    // process (tests call it directly).  GNU permutation lets options follow
    // the operands.
    optind = 0;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":vho:j:", longopts, NULL)) != -1) {
        switch (c) {
        case OPT_TOLERANCE:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--tolerance", rules[nrules++] = optarg;
            if (parse_double(optarg, 0, 255, &s.tolerance) < 0)
                return usage_error("--tolerance '%s': expected a number from 0 to 255", optarg);
            tolerance_given = 1;
            break;
        case OPT_MAX_PIXELS:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--max-pixels", rules[nrules++] = optarg;
            if (parse_max_pixels(optarg, &s) < 0)
                return usage_error("--max-pixels '%s': expected a pixel count N >= 0 or a "
                                   "percentage P%% from 0 to 100", optarg);
            max_pixels_given = 1;
            break;
        case OPT_THRESHOLD: {
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--threshold", rules[nrules++] = optarg;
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
        case OPT_STRICT:
            if (nrules + 1 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--strict";
            s.strict = 1;
            break;
        case OPT_MANIFEST:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--manifest", rules[nrules++] = optarg;
            s.manifest = optarg;
            break;
        case OPT_NO_MANIFEST:
            if (nrules + 1 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--no-manifest";
            s.manifest = "";
            break;
        case OPT_MASK:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--mask", rules[nrules++] = optarg;
            s.mask_path = optarg;
            break;
        case OPT_IGNORE_AA:
            if (nrules + 1 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--ignore-aa";
            s.ignore_aa = 1;
            break;
        case 'j': {
            long n;
            if (parse_long(optarg, 1, 256, &n) < 0)
                return usage_error("-j '%s': expected a number of threads from 1 to 256", optarg);
            s.jobs = (int)n;
            break;
        }
        case OPT_DPI:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--dpi", rules[nrules++] = optarg;
            if (parse_double(optarg, 1, 2400, &s.dpi) < 0)
                return usage_error("--dpi '%s': expected a number from 1 to 2400", optarg);
            break;
        case OPT_MAX_IMAGE_PIXELS: {
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--max-image-pixels", rules[nrules++] = optarg;
            long n;
            if (parse_long(optarg, 1, 1L << 30, &n) < 0)
                return usage_error("--max-image-pixels '%s': expected an integer from 1 to 1073741824", optarg);
            s.max_image_pixels = n;
            break;
        }
        case OPT_MAX_VIDEO_PIXELS: {
            long n;
            if (parse_long(optarg, 1, 1L << 40, &n) < 0)
                return usage_error("--max-video-pixels '%s': expected an integer from 1 to 1099511627776", optarg);
            s.max_video_pixels = (double)n;
            break;
        }
        case OPT_UPDATE:
            s.update = 1;
            break;
        case OPT_GENERATE:
            s.generate_dir = optarg;
            break;
        case OPT_HASHES:
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--hashes", rules[nrules++] = optarg;
            s.hashes = optarg;
            break;
        case OPT_WRITE_HASHES:
            s.write_hashes = optarg;
            break;
        case OPT_JUNIT:
            s.junit_path = optarg;
            break;
        case OPT_COLOR_THRESHOLD:
            if (parse_double(optarg, 0, 1, &s.color_threshold) < 0)
                return usage_error("--color-threshold '%s': expected a number from 0 to 1", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--color-threshold", rules[nrules++] = optarg;
            rule_given = 1;
            break;
        case OPT_COLOR_METRIC:
            if (strcmp(optarg, "oklab") == 0) s.color_metric = PDC_COLOR_OKLAB;
            else if (strcmp(optarg, "yiq") == 0) s.color_metric = PDC_COLOR_YIQ;
            else return usage_error("--color-metric '%s': expected oklab or yiq", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--color-metric", rules[nrules++] = optarg;
            break;
        case OPT_COMPOSITE:
            s.composite = 1;
            if (optarg && pdc_parse_color(optarg, s.composite_bg) < 0)
                return usage_error("--composite=%s: expected white, black or #RRGGBB", optarg);
            // --composite and --composite=COLOR are one word each
            if (nrules + 1 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = argv[optind - 1];
            break;
        case OPT_PNG_TRNS:
            if (strcmp(optarg, "apply") == 0) s.png_trns = PDC_TRNS_APPLY;
            else if (strcmp(optarg, "matplotlib") == 0) s.png_trns = PDC_TRNS_MATPLOTLIB;
            else return usage_error("--png-trns '%s': expected apply or matplotlib", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--png-trns", rules[nrules++] = optarg;
            break;
        case OPT_MIN_SSIM:
            if (parse_double(optarg, 0, 1, &s.min_ssim) < 0)
                return usage_error("--min-ssim '%s': expected a number from 0 to 1", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--min-ssim", rules[nrules++] = optarg;
            rule_given = 1;
            break;
        case OPT_MAX_REGION: {
            long n;
            if (parse_long(optarg, 0, LONG_MAX, &n) < 0)
                return usage_error("--max-region '%s': expected a pixel count N >= 0", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--max-region", rules[nrules++] = optarg;
            s.max_region = n;
            rule_given = 1;
            break;
        }
        case OPT_ABS:
        case OPT_REL:
            if (parse_double(optarg, 0, HUGE_VAL, c == OPT_ABS ? &s.abs_tol : &s.rel_tol) < 0)
                return usage_error("%s '%s': expected a number >= 0", c == OPT_ABS ? "--abs" : "--rel", optarg);
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0]))
                rules[nrules++] = c == OPT_ABS ? "--abs" : "--rel", rules[nrules++] = optarg;
            break;
        case OPT_KEY:
            s.key = optarg;
            if (nrules + 2 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--key", rules[nrules++] = optarg;
            break;
        case OPT_INTERPOLATE:
            s.interpolate = 1;
            if (nrules + 1 <= (int)(sizeof rules / sizeof rules[0])) rules[nrules++] = "--interpolate";
            break;
        case OPT_CALIBRATE:
            calibrate = 1;
            break;
        case OPT_FLAKY:
            flaky = 1;
            break;
        case OPT_FACTOR:
            if (parse_double(optarg, 1, 1e6, &factor) < 0)
                return usage_error("--factor '%s': expected a number from 1 to 1000000", optarg);
            break;
        case 'o':
            output = optarg;
            break;
        case OPT_ONLY:
            if (nonly >= PD_COMPARE_MAX_ONLY)
                return usage_error("--only given more than %d times", PD_COMPARE_MAX_ONLY);
            only[nonly++] = optarg;
            break;
        case OPT_FORMAT:
            if (strcmp(optarg, "github") == 0) github = 1;
            else if (strcmp(optarg, "text") == 0) github = 0;
            else return usage_error("--format '%s': expected text or github", optarg);
            break;
        case OPT_ENV:
            env_mode = 1;
            break;
        case 'v':
            verbose = 1;
            break;
        case 'h':
            fputs(usage_text, stdout);
            return pd_cli_check_stdout(cli);
        case ':':
            return usage_error("option '%s' needs a value", argv[optind - 1]);
        default:
            return usage_error("unknown option '%s'", argv[optind - 1]);
        }
    }
    int nop = argc - optind;
    if (calibrate || flaky)
        return pd_cmd_compare_calibrate(cli, &s, argc - optind, argv + optind, calibrate, flaky,
                                        factor, output, json);
    if (output || factor != 2)
        return usage_error("%s is for --calibrate", output ? "-o" : "--factor");
    if (env_mode) {
        if (nop != 2) return usage_error("--env needs two fingerprints: A B (run directories, summary.json or environment files)");
        return env_only(cli, argv[optind], argv[optind + 1], json);
    }
    if (nop != 2 && !(nop == 1 && s.hashes)) {
        if (nop < 2) return usage_error(s.hashes ? "needs ACTUAL" : "needs EXPECTED and ACTUAL");
        return usage_error("unexpected argument '%s'", argv[optind + 2]);
    }
    const char* expected = nop == 2 ? argv[optind] : NULL;
    const char* actual = argv[optind + nop - 1];
    if (s.update && !expected)
        return usage_error("--update needs EXPECTED (for hashes use --write-hashes)");
    if (nonly && !s.update && !s.generate_dir)
        return usage_error("--only needs --update or --generate: it names the pairs they copy");
    s.only = only;
    s.nonly = nonly;
    // The command that accepts one failing pair: this comparison again, with
    // its rules, plus --update --only NAME (compare_env.h adds the last three).
    const char* accept[4 + 2 * PD_COMPARE_MAX_RULE_OPTS];
    int nacc = 0;
    accept[nacc++] = "pendulum";
    accept[nacc++] = "compare";
    if (expected) accept[nacc++] = expected;
    accept[nacc++] = actual;
    for (int i = 0; i < nrules; i++) accept[nacc++] = rules[i];
    s.accept_argv = accept;
    s.accept_argc = nacc;
    // A pixel budget alone means "up to N pixels may change", which the
    // exact-match default RMS rule would veto.
    if ((max_pixels_given || rule_given) && !tolerance_given) s.tolerance = -1;
    // pixelmatch's verdict is its count of mismatched pixels.
    if (s.color_threshold >= 0 && !max_pixels_given && !tolerance_given) s.max_pixels = 0;
    struct stat st;
    if (s.diff_path && expected && stat(expected, &st) == 0 && S_ISDIR(st.st_mode))
        return usage_error("--diff %s: needs two images or two videos; for directories use "
                           "--report DIR", s.diff_path);

    // Our messages name the file and the cause; libav's lines would repeat them.
    s.verbose = verbose;
    FILE* text = json ? stderr : stdout;
    pdc_result res;
    char err[512];
    int r = pdc_compare(expected, actual, &s, &res, err, sizeof err);
    int code = r < 0 ? pd_cli_exit(r) : pdc_result_exit_code(&res);
    for (int i = 0; i < res.npair; i++) {
        const pdc_pair* p = &res.pair[i];
        // New files are listed with -v or when they fail (--strict); the summary counts them.
        int quiet_new = p->status == PDC_NEW && !s.strict;
        if (verbose || !res.directories || (p->status != PDC_PASS && !quiet_new)) print_pair(text, p);
    }
    for (int i = 0; r == 0 && i < res.npair; i++) {
        const pdc_pair* p = &res.pair[i];
        if (p->updated && s.update && (p->status == PDC_DIFFER || p->status == PDC_NEW))
            pd_cli_textf(text, "%s %s (%s%s%s)\n", p->status == PDC_NEW ? "added" : "updated", p->expected,
                    pdc_status_name(p->status), p->has_metrics ? ", was " : "",
                    p->has_metrics ? p->message : "");
        if (p->generated && s.generate_dir)
            pd_cli_textf(text, "generated %s/%s\n", s.generate_dir, p->name);
    }
    if (r == 0 && code != 0 && res.nenv_change > 0) {
        char* env = pdc_env_changes_text(res.env_change, res.nenv_change);
        pd_cli_textf(text, "environment changed (%s -> %s): %s\n", res.env_expected, res.env_actual,
                     env ? env : "out of memory");
        free(env);
    }
    if (r == 0 && res.env_stored) pd_cli_textf(text, "environment: %s\n", res.env_stored);
    if (r == 0 && github) {
        char* ann = pdc_github_annotations(&res, &s);
        if (ann) fputs(ann, text);
        else code = pd_cli_fail(cli, PD_ERR_NOMEM, NULL);
        free(ann);
    }
    if (res.directories && r == 0)
        fprintf(text, "pendulum compare: %d pairs: %d pass, %d differ, %d missing, %d new%s, "
                      "%d unreadable; %d ignored%s\n",
                res.npair, res.npass, res.ndiffer, res.nmissing, res.nnew,
                s.strict ? " (failing: --strict)" : "", res.nerror, res.nignored,
                res.nupdated ? "; baselines updated" : "");
    if (r == 0 && s.junit_path) pd_cli_textf(text, "junit: %s\n", s.junit_path);
    if (r == 0 && s.write_hashes) pd_cli_textf(text, "hashes: %s\n", s.write_hashes);
    if (r == 0 && s.diff_path && !res.directories && res.npair == 1 && !res.pair[0].has_metrics)
        pd_cli_textf(text, "no diff image written to %s: nothing to compare pixel by pixel\n", s.diff_path);
    if (r < 0) pd_cli_textf(stderr, "pendulum compare: %s\n", err);
    else if (s.report_dir) pd_cli_textf(text, "report: %s/index.html\n", s.report_dir);
    if (json) {
        if (r < 0) {
            // Keep stdout parseable even when nothing could be compared.
            // (valid UTF-8 too: the message may quote a file name).
            char* clean = pdc_utf8_clean(err);
            fprintf(stdout, "{ \"passed\": false, \"exit_code\": %d, \"error\": \"", code);
            for (const char* q = clean ? clean : "out of memory"; *q; q++) {
                if (*q == '"' || *q == '\\') fputc('\\', stdout);
                if ((unsigned char)*q >= 0x20) fputc(*q, stdout);
            }
            fputs("\" }\n", stdout);
            free(clean);
        } else {
            char* txt = pdc_result_json(&res, &s);
            if (!txt) {
                code = pd_cli_fail(cli, PD_ERR_NOMEM, NULL);
            } else {
                fputs(txt, stdout);
                fputc('\n', stdout);
                free(txt);
            }
        }
    }
    // A full disk or a closed pipe on stdout is a failure, not silence.
    if (pd_cli_check_stdout(cli)) code = PD_EXIT_OUTPUT;
    pdc_result_free(&res);
    return code;
}
