/* t8004-report — the HTML report as a browser shows it.  Headless
 * Chromium loads index.html from disk: a screenshot must show the page and
 * the three images of the failing pair (their distinctive colours, the diff's
 * magenta block), and the DOM after load must report every <img> with its
 * natural width and none broken.  A report with one image removed must show
 * it broken (so the check can fail).  Skips (TAP SKIP) without Chromium:
 * apt-get install chromium.  $PD_CHROMIUM names another browser binary. */
#include "compare/compare.h"
#include "compare_util.h"
#include "tap.h"

enum { W = 120, H = 90 };

static const uint8_t base_rgb[3] = { 40, 90, 200 };    // expected's fill
static const uint8_t block_rgb[3] = { 250, 230, 0 };   // actual's changed block

static int find_exe(const char* name, char* out, size_t len)
{
    const char* path = getenv("PATH");
    if (!path) return 0;
    char* dirs = strdup(path);
    int found = 0;
    for (char* d = strtok(dirs, ":"); d && !found; d = strtok(NULL, ":")) {
        snprintf(out, len, "%s/%s", d, name);
        found = access(out, X_OK) == 0;
    }
    free(dirs);
    return found;
}

static int chromium(const char* exe, const char* profile, const char* what, const char* url,
                    const char* out)
{
    char cmd[4096];
    // The flags keep a headless run off the network and out of the user's profile.
    snprintf(cmd, sizeof cmd,
             "timeout 120 '%s' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
             "--disable-background-networking --disable-component-update --disable-sync "
             "--user-data-dir='%s' --window-size=1200,900 --virtual-time-budget=3000 %s '%s' "
             "> '%s' 2>/dev/null",
             exe, profile, what, url, out);
    return system(cmd);
}

static int near_rgb(const uint8_t* p, int r, int g, int b)
{
    return abs(p[0] - r) <= 8 && abs(p[1] - g) <= 8 && abs(p[2] - b) <= 8;
}

static int count(const char* s, const char* what)
{
    int n = 0;
    for (const char* q = s ? strstr(s, what) : NULL; q; q = strstr(q + 1, what)) n++;
    return n;
}

int main(void)
{
    char exe[1024] = "";
    const char* env = getenv("PD_CHROMIUM");
    if (env && *env) snprintf(exe, sizeof exe, "%s", env);
    else if (!find_exe("chromium", exe, sizeof exe) && !find_exe("chromium-browser", exe, sizeof exe))
        exe[0] = 0;
    if (!exe[0] || access(exe, X_OK) != 0) {
        printf("1..0 # SKIP chromium not installed (apt-get install chromium), report not viewed\n");
        return 0;
    }
    char dir[512];
    if (cu_tmpdir(dir, sizeof dir, "cmprep") < 0) {
        ok(0, "temporary directory");
        return tap_done();
    }
    char de[600], da[600], rep[600], profile[600], p[900];
    cu_path(de, sizeof de, dir, "expected");
    cu_path(da, sizeof da, dir, "actual");
    cu_path(rep, sizeof rep, dir, "report");
    cu_path(profile, sizeof profile, dir, "profile");
    mkdir(de, 0777);
    mkdir(da, 0777);
    mkdir(profile, 0777);

    pdr_image e, a;
    pdr_image_alloc(&e, W, H);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint8_t* q = cu_px(&e, x, y);
            int border = x < 4 || y < 4;    // a darker frame so the faded copy has structure
            for (int c = 0; c < 3; c++) q[c] = (uint8_t)(border ? base_rgb[c] / 2 : base_rgb[c]);
            q[3] = 255;
        }
    cu_copy(&a, &e);
    for (int y = 30; y < 70; y++)
        for (int x = 40; x < 90; x++) memcpy(cu_px(&a, x, y), block_rgb, 3);
    snprintf(p, sizeof p, "%s/plot.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/plot.png", da); cu_write(p, &a);
    snprintf(p, sizeof p, "%s/same.png", de); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/same.png", da); cu_write(p, &e);
    snprintf(p, sizeof p, "%s/gone.png", de); cu_write(p, &e);

    pdc_settings s;
    pdc_default_settings(&s);
    s.report_dir = rep;
    pdc_result res;
    char err[512];
    int r = pdc_compare(de, da, &s, &res, err, sizeof err);
    ok(r == 0 && pdc_result_exit_code(&res) == 1 && res.npair == 3, "report made: exit %d, %d pairs",
       pdc_result_exit_code(&res), res.npair);
    pdc_result_free(&res);

    char url[1024], shot[700], dom[700];
    snprintf(url, sizeof url, "file://%s/index.html", rep);
    cu_path(shot, sizeof shot, dir, "shot.png");
    cu_path(dom, sizeof dom, dir, "dom.html");
    char what[800];
    snprintf(what, sizeof what, "--screenshot='%s'", shot);
    chromium(exe, profile, what, url, cu_path(p, sizeof p, dir, "shot.log"));
    pdr_image sc;
    int rs = pdr_png_read(shot, &sc, err, sizeof err);
    ok(rs == 0 && sc.width == 1200 && sc.height == 900, "screenshot taken: %dx%d", sc.width, sc.height);
    if (rs == 0) {
        long nonwhite = 0, magenta = 0, base = 0, block = 0;
        for (int y = 0; y < sc.height; y++)
            for (int x = 0; x < sc.width; x++) {
                const uint8_t* q = cu_px(&sc, x, y);
                if (q[0] < 240 || q[1] < 240 || q[2] < 240) nonwhite++;
                if (near_rgb(q, 255, 0, 255)) magenta++;
                if (near_rgb(q, base_rgb[0], base_rgb[1], base_rgb[2])) base++;
                if (near_rgb(q, block_rgb[0], block_rgb[1], block_rgb[2])) block++;
            }
        long px = (long)sc.width * sc.height;
        ok(nonwhite > px / 100, "screenshot not blank: %ld of %ld pixels not white", nonwhite, px);
        // The legend's swatch is 10x10; the diff's block is 50x40 = 2000 pixels.
        ok(magenta >= 1500, "diff image shown: %ld magenta pixels (block of 2000)", magenta);
        ok(block >= 1500, "actual image shown: %ld pixels of its changed block", block);
        // expected (whole) + actual (outside the block) + the passing and missing
        // pairs' copies: well over one image's worth.
        ok(base >= W * H, "expected image shown: %ld pixels of its fill", base);
        pdr_image_free(&sc);
    }

    chromium(exe, profile, "--dump-dom", url, dom);
    char* html = cu_slurp(dom);
    ok(html && strstr(html, "pendulum compare"), "DOM dumped (%ld bytes)", html ? (long)strlen(html) : 0L);
    int imgs = count(html, "<img ");
    ok(imgs == 4, "4 images in the page (plot: expected, actual, diff; gone: expected): %d", imgs);
    ok(html && strstr(html, "data-images=\"4\"") && strstr(html, "data-images-broken=\"0\""),
       "load script ran: 4 images, none broken");
    char nw[64];
    snprintf(nw, sizeof nw, "data-natural-width=\"%d\"", W);
    ok(count(html, nw) == 4, "every image loaded at its natural width %d: %d of 4", W, count(html, nw));
    free(html);

    // Negative control: take the diff away, the page must say so.
    snprintf(p, sizeof p, "%s/img/001-plot.png-diff.png", rep);
    ok(unlink(p) == 0, "removed the diff image");
    chromium(exe, profile, "--dump-dom", url, dom);
    html = cu_slurp(dom);
    ok(html && strstr(html, "data-images-broken=\"1\"") && count(html, nw) == 3,
       "with the diff removed: 1 broken image, 3 loaded");
    free(html);

    pdr_image_free(&e);
    pdr_image_free(&a);
    if (getenv("PD_KEEP_TMP")) printf("# kept %s\n", dir);
    else cu_rmtree(dir);
    return tap_done();
}
