/* Disc area proportional to mass in the animation frames: the first frame
 * of runs with masses (0.5, 2), (2, 2) and (0.01, 2) kg; each disc's radius
 * is measured from its fill pixels (plus the outline width of the style). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/pngio.h"
#include "frames/scene.h"
#include "tap.h"

static int is_fill(const uint8_t* p, const float* c)
{
    for (int k = 0; k < 3; k++)
        if (fabs(p[k] - 255.0 * c[k]) > 2) return 0;
    return 1;
}

/* Radii (px, outline included) of the two discs: fill pixels split at the
 * x midway between the extreme ones (the masses sit up and to the right). */
static int radii(const char* png, double* r1, double* r2)
{
    pdr_image img;
    char err[256];
    if (pdr_png_read(png, &img, err, sizeof err) < 0) return -1;
    pdr_scene_style st;
    pdr_scene_default_style(&st);
    int xmin = img.width, xmax = -1;
    for (int y = 0; y < img.height; y++)
        for (int x = 0; x < img.width; x++)
            if (is_fill(img.data + (size_t)y * img.stride + 4 * x, st.mass)) {
                if (x < xmin) xmin = x;
                if (x > xmax) xmax = x;
            }
    double mid = 0.5 * (xmin + xmax);
    long n1 = 0, n2 = 0;
    for (int y = 0; y < img.height; y++)
        for (int x = 0; x < img.width; x++)
            if (is_fill(img.data + (size_t)y * img.stride + 4 * x, st.mass)) {
                if (x < mid) n1++;
                else n2++;
            }
    pdr_image_free(&img);
    // The heavier (outer) disc has the style's radius R and outline e = R * edge/radius.
    double f1 = sqrt(n1 / M_PI), f2 = sqrt(n2 / M_PI);
    double e = f2 / (1 - st.edge_width / st.mass_radius) * st.edge_width / st.mass_radius;
    *r1 = f1 + fmin(e, f1);
    *r2 = f2 + e;
    return 0;
}

static double ratio_for(const char* pd, const char* dir, const char* masses)
{
    char cmd[4096], png[4200];
    snprintf(cmd, sizeof cmd, "'%s' run -q -o '%s/%s' --no-figures --no-video --set model.mass=%s "
             "--set animation.t_end=0.2 --set animation.trail=0", pd, dir, masses, masses);
    if (system(cmd) != 0) return -1;
    snprintf(png, sizeof png, "%s/%s/frames/frame_0000.png", dir, masses);
    double r1, r2;
    if (radii(png, &r1, &r2) < 0) return -1;
    return (r1 * r1) / (r2 * r2);
}

int main(void)
{
    const char* pd = getenv("PD_PENDULUM");
    char dir[] = "/tmp/pd_discs_XXXXXX";
    if (!ok(pd && mkdtemp(dir), "PD_PENDULUM set, temporary directory")) return tap_done();
    double a = ratio_for(pd, dir, "0.5,2");
    ok(fabs(a - 0.25) < 0.04, "masses 0.5 and 2 kg: disc areas 1:4 (%.3f)", a);
    double b = ratio_for(pd, dir, "2,2");
    ok(fabs(b - 1.0) < 0.04, "equal masses: equal discs (%.3f)", b);
    double c = ratio_for(pd, dir, "0.01,2");
    ok(fabs(c - 0.35 * 0.35) < 0.04, "0.01 and 2 kg: the small disc kept at 0.35 of the radius (%.3f)", c);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) ok(0, "cleanup");
    return tap_done();
}
