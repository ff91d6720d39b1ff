/* t8005-compare-cli — `pendulum compare` through pd_cmd_compare, in-process:
 * exit codes, messages, option parsing, --json, --diff, --report, the
 * manifest, --update / --generate, --junit, and the bounds of issue #14
 * (argv[1] = compare_cli, for the /dev/full check). */
#include "cli/cmd_compare.h"
#include "compare_util.h"
#include "tap.h"

#include <json-c/json.h>
#include <sys/wait.h>

static char* g_out;
static char* g_err;

/* Runs the CLI; output in g_out / g_err until the next call. */
static int cli(const char* a1, const char* a2, const char* a3, const char* a4, const char* a5,
               const char* a6)
{
    const char* args[] = { "compare", a1, a2, a3, a4, a5, a6, NULL };
    free(g_out);
    free(g_err);
    g_out = g_err = NULL;
    int code = cu_run(pd_cmd_compare, args, &g_out, &g_err);
    if (!g_out) g_out = strdup("");
    if (!g_err) g_err = strdup("");
    // One line each, so they can go into TAP descriptions.
    for (char* q = g_out; *q; q++) if (*q == '\n') *q = ' ';
    for (char* q = g_err; *q; q++) if (*q == '\n') *q = ' ';
    return code;
}

static int has(const char* s, const char* what)
{
    return s && strstr(s, what) != NULL;
}

static void test_usage(const char* pe)
{
    int c = cli(NULL, NULL, NULL, NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "needs EXPECTED and ACTUAL"), "no operands: exit %d, '%s'", c, g_err);
    c = cli("--help", NULL, NULL, NULL, NULL, NULL);
    ok(c == 0 && has(g_out, "Usage: pendulum compare") && has(g_out, "--max-pixels"), "--help: exit %d", c);
    c = cli(pe, pe, "--tolerance", "abc", NULL, NULL);
    ok(c == 2 && has(g_err, "--tolerance 'abc'"), "--tolerance abc: exit %d, '%s'", c, g_err);
    c = cli(pe, pe, "--tolerance", "-1", NULL, NULL);
    ok(c == 2 && has(g_err, "--tolerance '-1'"), "--tolerance -1: exit %d", c);
    c = cli(pe, pe, "--threshold", "300", NULL, NULL);
    ok(c == 2 && has(g_err, "--threshold '300'"), "--threshold 300: exit %d", c);
    c = cli(pe, pe, "--max-pixels", "5x", NULL, NULL);
    ok(c == 2 && has(g_err, "--max-pixels '5x'"), "--max-pixels 5x: exit %d", c);
    c = cli(pe, pe, "--max-pixels", "150%", NULL, NULL);
    ok(c == 2 && has(g_err, "--max-pixels '150%'"), "--max-pixels 150%%: exit %d", c);
    c = cli(pe, pe, "--bogus", NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "unknown option '--bogus'"), "--bogus: exit %d, '%s'", c, g_err);
    c = cli(pe, pe, "--tolerance", NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "needs a value"), "--tolerance without value: exit %d, '%s'", c, g_err);
    c = cli(pe, pe, pe, NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "unexpected argument"), "three operands: exit %d", c);
}

static void test_images(const char* dir)
{
    char pe[600], pa[600], pw[600], pt[600], pn[600], pal[600], pd[600], rep[600], p[900];
    pdr_image e, a, w, al;
    cu_pattern(&e, 40, 30);
    cu_copy(&a, &e);
    cu_px(&a, 5, 6)[2] ^= 0x10;   // one pixel, blue off by 16
    cu_pattern(&w, 30, 40);
    cu_copy(&al, &e);
    cu_px(&al, 0, 0)[3] = 200;    // alpha only
    cu_write(cu_path(pe, sizeof pe, dir, "e.png"), &e);
    cu_write(cu_path(pa, sizeof pa, dir, "a.png"), &a);
    cu_write(cu_path(pw, sizeof pw, dir, "w.png"), &w);
    cu_write(cu_path(pal, sizeof pal, dir, "alpha.png"), &al);
    cu_write_text(cu_path(pn, sizeof pn, dir, "n.png"), "GIF89a, not a PNG");
    char* bytes = cu_slurp(pe);
    FILE* f = fopen(cu_path(pt, sizeof pt, dir, "t.png"), "wb");
    fwrite(bytes, 1, (size_t)cu_file_size(pe) - 20, f);   // the IEND chunk and more cut off
    fclose(f);
    free(bytes);

    test_usage(pe);

    int c = cli(pe, pe, NULL, NULL, NULL, NULL);
    ok(c == 0 && has(g_out, "pass") && has(g_out, "rms 0.0000"), "identical: exit %d, '%s'", c, g_out);
    c = cli(pe, pa, NULL, NULL, NULL, NULL);
    ok(c == 1 && has(g_out, "DIFFER") && has(g_out, "rms 0.2667") && has(g_out, "pixels 1 "),
       "one pixel: exit %d, '%s'", c, g_out);
    c = cli(pe, pa, "--tolerance", "0.27", NULL, NULL);
    ok(c == 0, "--tolerance 0.27 >= rms 0.2667: exit %d", c);
    c = cli("--tolerance", "0.26", pe, pa, NULL, NULL);
    ok(c == 1, "--tolerance 0.26 before the operands: exit %d", c);
    c = cli(pe, pa, "--max-pixels", "1", NULL, NULL);
    ok(c == 0, "--max-pixels 1 alone replaces the exact rule: exit %d", c);
    c = cli(pe, pa, "--max-pixels", "0", NULL, NULL);
    ok(c == 1 && has(g_out, "--max-pixels 0"), "--max-pixels 0: exit %d", c);
    c = cli(pe, pa, "--max-pixels", "1", "--tolerance", "0");
    ok(c == 1 && has(g_out, "RMS"), "--max-pixels 1 --tolerance 0: both rules, exit %d", c);
    c = cli(pe, pa, "--max-pixels", "0.1%", NULL, NULL);
    ok(c == 0, "--max-pixels 0.1%%: 1 of 1200 pixels passes, exit %d", c);
    c = cli(pe, pa, "--max-pixels", "0.05%", NULL, NULL);
    ok(c == 1, "--max-pixels 0.05%%: exit %d", c);
    c = cli(pe, pa, "--threshold", "16", "--max-pixels", "0");
    ok(c == 0, "--threshold 16: a change of 16 is not a differing pixel, exit %d", c);
    c = cli(pe, pal, "--tolerance", "10", NULL, NULL);
    ok(c == 1 && has(g_out, "opaque"), "alpha-only change fails at tolerance 10: '%s'", g_out);
    c = cli(pe, pw, NULL, NULL, NULL, NULL);
    ok(c == 1 && has(g_out, "size differs: expected 40x30, actual 30x40"), "sizes: exit %d, '%s'", c, g_out);
    c = cli(pe, pt, NULL, NULL, NULL, NULL);
    ok(c == 2 && has(g_out, "t.png") && has(g_out, "corrupt PNG"), "truncated: exit %d, '%s'", c, g_out);
    c = cli(pn, pe, NULL, NULL, NULL, NULL);
    ok(c == 2 && has(g_out, "not a PNG"), "not a PNG: exit %d", c);
    cu_path(p, sizeof p, dir, "absent.png");
    c = cli(pe, p, NULL, NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "absent.png") && has(g_err, "No such file"), "missing path: exit %d, '%s'",
       c, g_err);

    // --json: stdout is the JSON alone.
    c = cli(pe, pa, "--json", NULL, NULL, NULL);
    json_object* jo = json_tokener_parse(g_out);
    json_object *passed, *code, *pairs, *p0, *m, *dp;
    int jok = jo && json_object_object_get_ex(jo, "passed", &passed)
              && json_object_object_get_ex(jo, "exit_code", &code)
              && json_object_object_get_ex(jo, "pairs", &pairs)
              && (p0 = json_object_array_get_idx(pairs, 0))
              && json_object_object_get_ex(p0, "metrics", &m)
              && json_object_object_get_ex(m, "diff_pixels", &dp);
    ok(c == 1 && jok && !json_object_get_boolean(passed) && json_object_get_int(code) == 1
           && json_object_get_int(dp) == 1,
       "--json: parses, passed false, exit_code 1, diff_pixels 1");
    ok(has(g_err, "DIFFER"), "--json: the text goes to stderr");
    json_object_put(jo);
    c = cli(pe, p, "--json", NULL, NULL, NULL);
    jo = json_tokener_parse(g_out);
    json_object* je;
    ok(c == 2 && jo && json_object_object_get_ex(jo, "error", &je)
           && has(json_object_get_string(je), "absent.png"),
       "--json with a missing path: JSON error object");
    json_object_put(jo);
    c = cli(pe, pe, "--json", NULL, NULL, NULL);
    jo = json_tokener_parse(g_out);
    json_object *m2, *psnr;
    ok(c == 0 && jo && json_object_object_get_ex(jo, "pairs", &pairs)
           && json_object_object_get_ex(json_object_array_get_idx(pairs, 0), "metrics", &m2)
           && json_object_object_get_ex(m2, "psnr", &psnr) && psnr == NULL,
       "--json identical: psnr is null (infinite)");
    json_object_put(jo);

    cu_path(pd, sizeof pd, dir, "d.png");
    c = cli(pe, pa, "--diff", pd, NULL, NULL);
    pdr_image d;
    ok(c == 1 && pdr_png_read(pd, &d, NULL, 0) == 0 && cu_px(&d, 5, 6)[0] == 255 && cu_px(&d, 5, 6)[1] == 0,
       "--diff: written, pixel (5,6) magenta");
    pdr_image_free(&d);
    c = cli(pe, pe, "--diff", pd, NULL, NULL);
    ok(c == 0 && pdr_png_read(pd, &d, NULL, 0) == 0 && cu_px(&d, 5, 6)[1] != 0,
       "--diff on a passing pair: written, nothing marked");
    pdr_image_free(&d);

    cu_path(rep, sizeof rep, dir, "report");
    c = cli(pe, pa, "--report", rep, NULL, NULL);
    ok(c == 1 && has(g_out, "report: ") && cu_file_size(cu_path(p, sizeof p, rep, "index.html")) > 0
           && cu_file_size(cu_path(p, sizeof p, rep, "report.json")) > 0,
       "--report: index.html and report.json written");
    c = cli(pe, pa, "--report", cu_path(p, sizeof p, dir, "e.png/sub"), NULL, NULL);
    ok(c == 2 && has(g_err, "--report"), "--report under a file: exit %d, '%s'", c, g_err);

    pdr_image_free(&e);
    pdr_image_free(&a);
    pdr_image_free(&w);
    pdr_image_free(&al);
}

static void test_dirs(const char* dir, const char* cli_exe, const char* script)
{
    char de[600], da[600], p[900];
    cu_path(de, sizeof de, dir, "gold");
    cu_path(da, sizeof da, dir, "out");
    mkdir(de, 0777);
    mkdir(da, 0777);
    pdr_image e, a;
    cu_pattern(&e, 16, 16);
    cu_copy(&a, &e);
    cu_px(&a, 2, 3)[0] ^= 0x04;   // off by 4
    snprintf(p, sizeof p, "%s/x.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/x.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/y.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/y.png", da); cu_write(p, &a);
    snprintf(p, sizeof p, "%s/z.png", de); cu_write(p, &e);

    int c = cli(de, da, NULL, NULL, NULL, NULL);
    ok(c == 1 && has(g_out, "MISSING z.png") && has(g_out, "DIFFER  y.png") && !has(g_out, "x.png"),
       "directories: exit %d; failures listed, passes not", c);
    ok(has(g_out, "3 pairs: 1 pass, 1 differ, 1 missing, 0 new, 0 unreadable"), "directories: summary line '%s'", g_out);
    c = cli(de, da, "-v", NULL, NULL, NULL);
    ok(has(g_out, "pass    x.png"), "--verbose lists passing pairs");
    c = cli(de, da, "--diff", "d.png", NULL, NULL);
    ok(c == 2 && has(g_err, "--report DIR"), "--diff with directories: usage error %d", c);

    // Manifest in EXPECTED: y.png within its tolerance, z.png missing.
    snprintf(p, sizeof p, "%s/tolerances", de);
    cu_write_text(p, "# per-golden tolerances\ny.png 0.5 - one pixel off by 4 is fine\n");
    c = cli(de, da, "--json", NULL, NULL, NULL);
    json_object* jo = json_tokener_parse(g_out);
    json_object *pairs, *ru, *ln, *rs;
    int jok = jo && json_object_object_get_ex(jo, "pairs", &pairs)
              && json_object_array_length(pairs) == 3
              && json_object_object_get_ex(json_object_array_get_idx(pairs, 1), "rules", &ru)
              && json_object_object_get_ex(ru, "manifest_line", &ln) && json_object_get_int(ln) == 2
              && json_object_object_get_ex(ru, "reason", &rs)
              && strcmp(json_object_get_string(rs), "one pixel off by 4 is fine") == 0;
    ok(c == 1 && jok && has(g_err, "MISSING z.png") && !has(g_err, "DIFFER"),
       "manifest: y.png passes by its line 2 with its reason, z.png missing fails (exit %d)", c);
    json_object_put(jo);
    c = cli(de, da, "--no-manifest", NULL, NULL, NULL);
    ok(c == 1 && has(g_out, "DIFFER  y.png"), "--no-manifest: y.png differs again");
    snprintf(p, sizeof p, "%s/z.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/only_here.png", da); cu_write(p, &e);
    c = cli(de, da, "-v", NULL, NULL, NULL);
    ok(c == 0 && has(g_out, "new     only_here.png") && has(g_out, "1 new"),
       "a file only in ACTUAL is new and passes: exit %d, '%s'", c, g_out);
    c = cli(de, da, "--strict", NULL, NULL, NULL);
    ok(c == 1 && has(g_out, "--strict"), "--strict: the new file fails, exit %d", c);
    // JUnit beside it.
    char ju[700];
    cu_path(ju, sizeof ju, dir, "junit.xml");
    c = cli(de, da, "--junit", ju, "--strict", NULL);
    char* xml = cu_slurp(ju);
    ok(c == 1 && xml && has(xml, "<testcase classname=\"pendulum.compare\" name=\"y.png\"")
           && has(xml, "<failure type=\"new\""),
       "--junit: a testcase per pair, the new file a failure under --strict");
    free(xml);
    // A bad manifest line: exit 2 naming file, line and value; nothing written.
    snprintf(p, sizeof p, "%s/tolerances", de);
    cu_write_text(p, "y.png 0.5\nz.png lots of slack\n");
    char rep[700];
    cu_path(rep, sizeof rep, dir, "badrep");
    c = cli(de, da, "--report", rep, NULL, NULL);
    ok(c == 2 && has(g_err, "tolerances:2") && has(g_err, "RMS 'lots'") && cu_file_size(rep) < 0,
       "bad manifest: exit %d, '%s', no report written", c, g_err);
    cu_write_text(p, "y.png 0.5 - ok\n*.png 0 threshold=999\n");
    c = cli(de, da, NULL, NULL, NULL, NULL);
    ok(c == 2 && has(g_err, "tolerances:2") && has(g_err, "threshold=999"), "bad option: '%s'", g_err);
    unlink(p);

    // --update: the differing y.png and the new file go into EXPECTED.
    c = cli(de, da, "--update", NULL, NULL, NULL);
    ok(c == 0 && has(g_out, "updated ") && has(g_out, "y.png") && has(g_out, "added ")
           && has(g_out, "only_here.png"),
       "--update: exit %d, says what changed: '%s'", c, g_out);
    c = cli(de, da, "--strict", NULL, NULL, NULL);
    ok(c == 0, "after --update everything passes, even --strict: exit %d", c);
    char gen[700];
    cu_path(gen, sizeof gen, dir, "gen");
    c = cli(de, da, "--generate", gen, NULL, NULL);
    ok(c == 0 && cu_file_size(cu_path(p, sizeof p, gen, "x.png")) > 0
           && cu_file_size(cu_path(p, sizeof p, gen, "only_here.png")) > 0,
       "--generate DIR: every ACTUAL file copied");
    pdr_image_free(&e);
    pdr_image_free(&a);
    (void)script;
    (void)cli_exe;
}

/* Issue #14, class 4: compare is bounded on any input. */
static void test_bounds(const char* dir, const char* cli_exe)
{
    char de[600], da[600], p[900];
    cu_path(de, sizeof de, dir, "b_exp");
    cu_path(da, sizeof da, dir, "b_act");
    mkdir(de, 0777);
    mkdir(da, 0777);
    pdr_image e;
    cu_pattern(&e, 8, 8);
    snprintf(p, sizeof p, "%s/a.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/a.png", da); cu_write(p, &e);
    // An empty subdirectory (qsort of nothing) and two symlinks to '.'.
    snprintf(p, sizeof p, "%s/empty", de); mkdir(p, 0777);
    snprintf(p, sizeof p, "%s/empty", da); mkdir(p, 0777);
    snprintf(p, sizeof p, "%s/loop1", da); ok(symlink(".", p) == 0, "symlink loop1 -> .");
    snprintf(p, sizeof p, "%s/loop2", da); ok(symlink(".", p) == 0, "symlink loop2 -> .");
    int c = cli(de, da, "--json", NULL, NULL, NULL);
    json_object* jo = json_tokener_parse(g_out);
    json_object *ign, *pairs;
    ok(c == 0 && jo && json_object_object_get_ex(jo, "pairs", &pairs)
           && json_object_array_length(pairs) == 1 && json_object_object_get_ex(jo, "ignored", &ign)
           && json_object_array_length(ign) == 2,
       "empty subdirectory and two links to '.': one pair, the links cut (exit %d)", c);
    json_object_put(jo);

    // A file name that is not UTF-8: JSON stays valid UTF-8.
    snprintf(p, sizeof p, "%s/bad\xff\xfe name.png", da); cu_write(p, &e);
    c = cli(de, da, "--json", NULL, NULL, NULL);
    jo = json_tokener_parse(g_out);
    int utf8 = 1;
    for (const unsigned char* q = (const unsigned char*)g_out; *q; q++)
        if (*q == 0xff || *q == 0xfe) utf8 = 0;
    ok(jo && utf8 && has(g_out, "bad\xef\xbf\xbd\xef\xbf\xbd name.png"),
       "invalid UTF-8 in a file name: JSON parses and holds U+FFFD");
    json_object_put(jo);
    snprintf(p, sizeof p, "%s/bad\xff\xfe name.png", da); unlink(p);

    // Headers claiming 100000 x 100000 and 32768 x 32768: refused before decoding.
    static const unsigned char ihdr_tail[] = { 8, 6, 0, 0, 0, 0, 0, 0, 0 };
    unsigned dims[2][2] = { { 100000, 100000 }, { 32768, 32768 } };
    for (int k = 0; k < 2; k++) {
        snprintf(p, sizeof p, "%s/huge%d.png", dir, k);
        FILE* f = fopen(p, "wb");
        static const unsigned char sig[] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13,
                                             'I', 'H', 'D', 'R' };
        fwrite(sig, 1, sizeof sig, f);
        for (int d = 0; d < 2; d++) {
            unsigned v = dims[k][d];
            unsigned char b[4] = { (unsigned char)(v >> 24), (unsigned char)(v >> 16),
                                   (unsigned char)(v >> 8), (unsigned char)v };
            fwrite(b, 1, 4, f);
        }
        fwrite(ihdr_tail, 1, sizeof ihdr_tail, f);
        // Megabytes of zero IDAT-looking garbage behind the header.
        char* junk = calloc(1, 1 << 20);
        for (int i = 0; i < 4; i++) fwrite(junk, 1, 1 << 20, f);
        free(junk);
        fclose(f);
        char small[700];
        snprintf(small, sizeof small, "%s/a.png", de);
        c = cli(small, p, NULL, NULL, NULL, NULL);
        ok(c == 2 && has(g_out, "more than the limit"),
           "%ux%u header against 8x8: exit %d, '%s'", dims[k][0], dims[k][1], c, g_out);
    }

    // Write errors on stdout are an output error (cli.h's table).
    if (cli_exe && access("/dev/full", W_OK) == 0) {
        char cmd[2400];
        snprintf(cmd, sizeof cmd, "'%s' compare '%s' '%s' --json > /dev/full 2>/dev/null", cli_exe, de, da);
        int st = system(cmd);
        ok(WIFEXITED(st) && WEXITSTATUS(st) == 5, "stdout on /dev/full: exit %d (an output error, as in every command)",
           WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    } else {
        ok(1, "# SKIP no /dev/full or no compare program");
    }
    pdr_image_free(&e);
}

int main(int argc, char** argv)
{
    char dir[512];
    if (cu_tmpdir(dir, sizeof dir, "cmpcli") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    test_images(dir);
    test_dirs(dir, argc > 1 ? argv[1] : NULL, NULL);
    test_bounds(dir, argc > 1 ? argv[1] : NULL);
    ok(!cu_has_tmp_files(dir), "no temporary files left behind");
    cu_rmtree(dir);
    free(g_out);
    free(g_err);
    return tap_done();
}
