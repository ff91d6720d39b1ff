/* compare_env's pieces alone (issue 21): GitHub's escapes, shell quoting,
 * the difference of two fingerprints and its words, --only matching. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare_env.h"
#include "tap.h"

static int same(char* got, const char* want)
{
    int r = got && strcmp(got, want) == 0;
    if (!r) printf("# got '%s', want '%s'\n", got ? got : "(null)", want);
    free(got);
    return r;
}

int main(void)
{
    ok(same(pdc_github_escape("a%b\r\nc:d,e", 0), "a%25b%0D%0Ac:d,e"), "message: %% CR LF escaped, ':' ',' kept");
    ok(same(pdc_github_escape("a%b\r\nc:d,e", 1), "a%25b%0D%0Ac%3Ad%2Ce"), "property: ':' and ',' escaped too");
    ok(same(pdc_github_escape("%3A", 1), "%253A"), "an escape in the input is itself escaped");
    ok(same(pdc_shell_quote("frames/frame_0001.png"), "frames/frame_0001.png"), "safe word: bare");
    ok(same(pdc_shell_quote("it's a $x"), "'it'\\''s a $x'"), "quote and dollar: single-quoted");
    ok(same(pdc_shell_quote(""), "''"), "empty word: ''");

    pdc_env a = { 0 }, b = { 0 };
    char* ka[] = { "FreeType", "Mesa", "Cairo", "x264" };
    char* va[] = { "2.12.1", "22.3.6", "1.16.0", "164" };
    char* kb[] = { "Cairo", "Mesa", "FreeType", "libvpx" };
    char* vb[] = { "1.16.0", "24.0.1", "2.13.2", "v1.13.0" };
    a.n = b.n = 4;
    a.key = ka; a.value = va; b.key = kb; b.value = vb;
    pdc_env_change* ch = NULL;
    int n = -1;
    int r = pdc_env_diff(&a, &b, &ch, &n);
    ok(r == 0 && n == 4, "four components differ (%d)", n);
    ok(same(pdc_env_changes_text(ch, n),
            "FreeType 2.12.1 -> 2.13.2, Mesa 22.3.6 -> 24.0.1, x264 164 -> (absent), libvpx (absent) -> v1.13.0"),
       "the words: EXPECTED's order, then ACTUAL's additions");
    pdc_env_changes_free(ch, n);
    ok(pdc_env_diff(&a, &a, &ch, &n) == 0 && n == 0 && !pdc_env_changes_text(ch, n), "a fingerprint against itself: nothing");
    pdc_env_changes_free(ch, n);

    pdc_env d;
    char err[256];
    const char dup[] = "{ \"environment\": { \"a\\u0007\": \"1\", \"a\\u001d\": \"2\", \"b\": \"x\\ny\" } }";
    r = pdc_env_parse(dup, strlen(dup), "dup.json", &d, err, sizeof err);
    ok(r == 0 && d.n == 2 && !strcmp(d.key[0], "a ") && !strcmp(d.value[0], "2") && !strcmp(d.value[1], "x y"),
       "control characters become spaces; keys equal after that keep the later value (n %d)", r == 0 ? d.n : -1);
    if (r == 0) pdc_env_free(&d);
    const char trunc[] = "{ \"environment\": { \"FreeType\": \"2.1";
    r = pdc_env_parse(trunc, strlen(trunc), "t.json", &d, err, sizeof err);
    ok(r < 0 && strstr(err, "t.json: not valid JSON (unexpected end of data)"), "truncated: %s", err);

    pdc_settings s;
    pdc_default_settings(&s);
    pdc_pair p;
    memset(&p, 0, sizeof p);
    p.name = "doc/report.pdf#page=2";
    p.page = 2;
    const char* g1[] = { "doc/*.pdf" };
    const char* g2[] = { "frames/*", "doc/report.pdf" };
    const char* g3[] = { "doc/*.png" };
    ok(pdc_only_match(&s, &p), "no --only: every pair");
    s.only = g1, s.nonly = 1;
    ok(pdc_only_match(&s, &p), "a PDF page matches by its file's name");
    s.only = g2, s.nonly = 2;
    ok(pdc_only_match(&s, &p), "any of several globs");
    s.only = g3, s.nonly = 1;
    ok(!pdc_only_match(&s, &p), "a glob that does not match");
    const char* argv[] = { "pendulum", "compare", "golden dir", "out" };
    s.accept_argv = argv, s.accept_argc = 4;
    p.name = "x[1]*.pdf#page=2";
    ok(same(pdc_accept_command(&s, &p), "pendulum compare 'golden dir' out --update --only 'x\\[1\\]\\*.pdf'"),
       "accepting command: quoted, the file's glob characters escaped");
    return tap_done();
}
