#include "cli/cmd_scenario.h"
#include "cli/cli.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pd_config.h"
#include "scenario/scenario.h"

/* every failure of `scenario` is its input (a name, a file) */
enum { EXIT_USAGE = PD_EXIT_INPUT };

static const char usage_text[] =
    "Usage: pendulum scenario [--keys | --list | --man | NAME]\n"
    "\n"
    "Without arguments, prints the embedded default scenario (what `pendulum run`\n"
    "runs without a file) with a comment line per key giving its meaning, unit\n"
    "and accepted range: a template to copy and edit.\n"
    "\n"
    "  -k, --keys                list every key: section.key, default, unit\n"
    "  -l, --list                list the installed example scenarios\n"
    "      --man                 print pendulum-scenario(5) as scdoc source\n"
    "  NAME                      print the installed example NAME (see --list)\n"
    "  -h, --help                this text\n"
    "\n"
    "Examples are read from " PD_DATADIR "/scenarios\n"
    "($PENDULUM_DATADIR/scenarios when that is set; " PD_DATADIR_REL "/scenarios\n"
    "beside the executable's directory when the installed tree was moved).\n";

/* ------------------------------------------------------------- helpers -- */

/* "x<i>d" with i = link: "x2d".  A name without <i> is copied. */
static const char* instance(const char* pattern, int link, char* buf, size_t size)
{
    const char* lt = strstr(pattern, "<i>");
    if (!lt) snprintf(buf, size, "%s", pattern);
    else snprintf(buf, size, "%.*s%d%s", (int)(lt - pattern), pattern, link, lt + 3);
    return buf;
}

/* "; meaning [unit], range: range" */
static void comment_line(FILE* f, const pd_key_info* k)
{
    char text[1024];
    snprintf(text, sizeof text, "%s%s%s%s, range: %s", k->desc, k->unit[0] ? " [" : "", k->unit,
             k->unit[0] ? "]" : "", k->range);
    // Wrapped at word boundaries: a scenario line must stay within what the
    // parser reads, and a printed default must read back.
    enum { WIDTH = 96 };
    const char* p = text;
    while (*p) {
        size_t n = strlen(p);
        if (n > WIDTH) {
            n = WIDTH;
            while (n > 0 && p[n] != ' ') n--;
            if (n == 0) n = WIDTH;
        }
        fprintf(f, "; %.*s\n", (int)n, p);
        p += n;
        while (*p == ' ') p++;
    }
}

static int load_default(pd_scenario* s)
{
    char err[512] = "";
    int rc = pd_scenario_default(s);
    if (rc == 0) rc = pd_scenario_load(s, NULL, err, sizeof err);
    if (rc == 0) rc = pd_scenario_finish(s, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "pendulum scenario: %s\n", err[0] ? err : "out of memory");
        pd_scenario_free(s);
    }
    return rc;
}

/* $PENDULUM_DATADIR, else the configured directory, else the same
 * directory relative to the executable's (a tree installed with DESTDIR or
 * moved elsewhere), else the configured one for the error message. */
static const char* data_dir(char* buf, size_t size)
{
    const char* d = getenv("PENDULUM_DATADIR");
    if (d && d[0]) return d;
    struct stat sb;
    if (stat(PD_DATADIR, &sb) == 0 && S_ISDIR(sb.st_mode)) return PD_DATADIR;
    char exe[2048];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        char* slash = strrchr(exe, '/');              // .../bin/pendulum -> .../bin
        if (slash) *slash = '\0';
        slash = strrchr(exe, '/');                    // .../bin -> ...
        if (slash) {
            *slash = '\0';
            snprintf(buf, size, "%s/%s", exe, PD_DATADIR_REL);
            if (stat(buf, &sb) == 0 && S_ISDIR(sb.st_mode)) return buf;
        }
    }
    return PD_DATADIR;
}

/* ------------------------------------------------------------- default -- */

static int print_default(void)
{
    pd_scenario s;
    if (load_default(&s) < 0) return EXIT_USAGE;
    printf("; The embedded default scenario of pendulum %s: `pendulum run` without a\n"
           "; file runs exactly this.  Each key's comment gives its meaning, unit and\n"
           "; accepted range (pendulum-scenario(5)).  A file names only the keys it\n"
           "; changes; --set SECTION.KEY=VALUE overrides after the file.\n", PD_VERSION);
    const char* section = "";
    pd_key_info k;
    char name[64];
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++) {
        if (strcmp(section, k.section) != 0) printf("\n[%s]\n", k.section);
        section = k.section;
        comment_line(stdout, &k);
        // A key the embedded default leaves unset is shown commented out,
        // with the default that then applies.
        int links = strstr(k.name, "<i>") ? s.model.links : 1;
        for (int link = 1; link <= links; link++) {
            instance(k.name, link, name, sizeof name);
            const char* v = pd_scenario_value(&s, k.section, name);
            if (v) printf("%s = %s\n", name, v);
            else printf("; %s = %s\n", name, k.def);
        }
    }
    pd_scenario_free(&s);
    return 0;
}

/* ---------------------------------------------------------------- keys -- */

static int print_keys(void)
{
    pd_key_info k;
    int wk = 0, wd = 0;
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++) {
        int n = (int)(strlen(k.section) + 1 + strlen(k.name));
        if (n > wk) wk = n;
        if ((int)strlen(k.def) > wd) wd = (int)strlen(k.def);
    }
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++) {
        int n = (int)(strlen(k.section) + 1 + strlen(k.name));
        printf("%s.%s%*s  %-*s  %s\n", k.section, k.name, wk - n, "", wd, k.def,
               k.unit[0] ? k.unit : "-");
    }
    return 0;
}

/* ------------------------------------------------------------ examples -- */

static int by_name(const void* a, const void* b)
{
    return strcmp(*(char* const*)a, *(char* const*)b);
}

/* The first comment line of a scenario file, without its marker. */
static void first_comment(const char* path, char* out, size_t size)
{
    out[0] = '\0';
    FILE* f = fopen(path, "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        char* p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (*p != ';' && *p != '#') {
            if (*p == '\n' || *p == '\r' || !*p) continue;
            break;
        }
        p++;
        while (*p == ' ' || *p == '\t') p++;
        p[strcspn(p, "\r\n")] = '\0';
        if (!*p) continue;
        snprintf(out, size, "%s", p);
        break;
    }
    fclose(f);
}

static int list_examples(void)
{
    char dir[4096], buf[4096];
    snprintf(dir, sizeof dir, "%s/scenarios", data_dir(buf, sizeof buf));
    DIR* d = opendir(dir);
    if (!d) {
        fprintf(stderr, "pendulum scenario: %s: cannot open: %s\n", dir, strerror(errno));
        return EXIT_USAGE;
    }
    char** names = NULL;
    size_t n = 0, cap = 0;
    int rc = 0;
    struct dirent* e;
    while ((e = readdir(d))) {
        size_t len = strlen(e->d_name);
        if (e->d_name[0] == '.' || len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0) continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 16;
            char** m = realloc(names, cap * sizeof *m);
            if (!m) goto nomem;
            names = m;
        }
        if (!(names[n] = strndup(e->d_name, len - 4))) goto nomem;
        n++;
    }
    qsort(names, n, sizeof *names, by_name);
    int w = 0;
    for (size_t i = 0; i < n; i++)
        if ((int)strlen(names[i]) > w) w = (int)strlen(names[i]);
    for (size_t i = 0; i < n; i++) {
        char path[4200], about[256];
        snprintf(path, sizeof path, "%s/%s.ini", dir, names[i]);
        first_comment(path, about, sizeof about);
        printf("%-*s  %s\n", w, names[i], about);
    }
    goto done;
nomem:
    fprintf(stderr, "pendulum scenario: out of memory\n");
    rc = EXIT_USAGE;
done:
    for (size_t i = 0; i < n; i++) free(names[i]);
    free(names);
    closedir(d);
    return rc;
}

static int print_example(const char* name)
{
    size_t len = strlen(name);
    if (len > 4 && strcmp(name + len - 4, ".ini") == 0) len -= 4;
    if (!len || name[0] == '.' || memchr(name, '/', len) || len > 255) {
        fprintf(stderr, "pendulum scenario: '%s': not an example name (see pendulum scenario"
                " --list)\n", name);
        return EXIT_USAGE;
    }
    char path[4400], buf[4096];
    snprintf(path, sizeof path, "%s/scenarios/%.*s.ini", data_dir(buf, sizeof buf), (int)len, name);
    FILE* f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "pendulum scenario: no example '%.*s' (%s: %s; see pendulum scenario"
                " --list)\n", (int)len, name, path, strerror(errno));
        return EXIT_USAGE;
    }
    char chunk[8192];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) fwrite(chunk, 1, n, stdout);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        fprintf(stderr, "pendulum scenario: %s: cannot read\n", path);
        return EXIT_USAGE;
    }
    return 0;
}

/* ----------------------------------------------------------------- man -- */

/* Text with scdoc's markup characters escaped. */
static void scd(FILE* f, const char* text)
{
    for (const char* p = text; *p; p++) {
        if (*p == '*' || *p == '_' || *p == '\\') fputc('\\', f);
        fputc(*p, f);
    }
}

static const char man_head[] =
    "# NAME\n\n"
    "pendulum-scenario - the scenario file of *pendulum*(1)\n\n"
    "# SYNOPSIS\n\n"
    "\\[_section_\\]++\n"
    "_key_ = _value_    ; _comment_\n\n"
    "*pendulum run* _SCENARIO.ini_ [*--set* _SECTION.KEY=VALUE_]...\n\n"
    "*pendulum scenario* [*--keys* | *--list* | _NAME_]\n\n"
    "# DESCRIPTION\n\n"
    "A scenario describes one run of *pendulum run*: the chain of links (*\\[model\\]*), its "
    "initial state (*\\[initial\\]*), the integration (*\\[solver\\]*), the animation "
    "(*\\[animation\\]*), the figures (*\\[figures\\]*) and what is written (*\\[output\\]*).\n\n"
    "It is an INI file of UTF-8 text: *\\[section\\]* headers and _key_ = _value_ lines; a line "
    "starting with *;* or *#* is a comment, and so is the rest of a line after \" ;\". "
    "Every key has a built-in default, the values of the embedded default scenario that "
    "*pendulum run* runs without a file and *pendulum scenario* prints; a file names only "
    "what it changes. Options *--set* _SECTION.KEY=VALUE_ apply in order after the file; "
    "the last value given wins. A key given twice in one file is an error.\n\n"
    "Values are checked for form where they are given and for range and consistency once "
    "the whole scenario is known, so a later *--set* may repair an earlier value and "
    "*links* may change after the per-link keys. Numbers are decimal (hexadecimal, nan and "
    "inf are refused); integer keys also take integral values such as 1e4. The lists "
    "*mass*, *length* and *formats* are comma separated and may continue on indented lines. "
    "A file is at most 1 MiB; a line at most 197 characters.\n\n"
    "Any error is one line naming the file and line (or the *--set* option), the key and the "
    "value; *pendulum* then exits with status 2 and writes nothing.\n\n"
    "A file for *pendulum sweep* is a scenario with one more section, *\\[sweep\\]*, naming "
    "the keys that vary from run to run (see *pendulum*(1)); *pendulum run* refuses it.\n\n"
    "# KEYS\n\n"
    "Each key is shown as _key_ = _default_, with its type, unit and accepted range. "
    "N is the number of links. *\\[initial\\]* holds four keys per link i = 1..N, "
    "written as patterns: *x<i>* stands for x1, x2, ... A position or rate a file "
    "does not give keeps its default; keys of links beyond N are an error in a "
    "file or *--set*, while the embedded default's extra links are dropped when "
    "*--set model.links* lowers N.\n";

static const char man_tail[] =
    "# EXAMPLES\n\n"
    "Three links of decreasing mass, started horizontally at rest, for 5 s, without video:\n\n"
    "```\n"
    "[model]\n"
    "links = 3\n"
    "mass = 1.0, 0.5, 0.25    ; kg\n"
    "length = 1.0             ; m, all links\n"
    "\n"
    "[initial]\n"
    "x1 = 1\n"
    "y1 = 0\n"
    "x1d = 0\n"
    "y1d = 0\n"
    "\n"
    "[solver]\n"
    "tf = 5\n"
    "\n"
    "[output]\n"
    "video = false\n"
    "```\n\n"
    "Start from the default and change one value on the command line:\n\n"
    "```\n"
    "pendulum scenario > my.ini\n"
    "pendulum run my.ini --set model.spring=0\n"
    "```\n\n"
    "# FILES\n\n"
    "_" PD_DATADIR "/scenarios/\\*.ini_\n"
    "\tThe example scenarios: *pendulum scenario --list* names them, *pendulum scenario* "
    "_NAME_ prints one, *pendulum run* _" PD_DATADIR "/scenarios/NAME.ini_ runs it.\n\n"
    "# SEE ALSO\n\n"
    "*pendulum*(1)\n";

static int print_man(void)
{
    printf("pendulum-scenario(5) \"pendulum %s\" \"File Formats\"\n\n", PD_VERSION);
    fputs(man_head, stdout);
    const char* section = "";
    pd_key_info k;
    for (int i = 0; pd_scenario_key_info(i, &k) == 0; i++) {
        if (strcmp(section, k.section) != 0) printf("\n## [%s]\n", k.section);
        section = k.section;
        fputs("\n*", stdout);
        scd(stdout, k.name);
        fputs("* = ", stdout);
        scd(stdout, k.def);
        // The meaning as a sentence, then type, unit and range on a line of their own.
        if (k.desc[0]) {
            printf("\n\t%c", toupper((unsigned char)k.desc[0]));
            scd(stdout, k.desc + 1);
        } else {
            fputs("\n\t(undocumented)", stdout);
        }
        printf(".++\nType: %s. Unit: ", k.type);
        scd(stdout, k.unit[0] ? k.unit : "none");
        fputs(". Range: ", stdout);
        scd(stdout, k.range);
        fputs(".\n", stdout);
    }
    fputs("\n", stdout);
    fputs(man_tail, stdout);
    return 0;
}

/* ---------------------------------------------------------------- main -- */

int pd_cmd_scenario(pd_cli* cli, int argc, char** argv)
{
    (void)cli;  // prints the scenario itself: nothing of the context applies
    enum { OPT_MAN = 256 };
    static const struct option opts[] = {
        {"keys", no_argument, NULL, 'k'}, {"list", no_argument, NULL, 'l'},
        {"man", no_argument, NULL, OPT_MAN}, {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int mode = 0, c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "klh", opts, NULL)) != -1) {
        switch (c) {
        case 'k': case 'l': case OPT_MAN:
            if (mode && mode != c) {
                fprintf(stderr, "pendulum scenario: --keys, --list and --man exclude each other"
                        " (see pendulum scenario --help)\n");
                return EXIT_USAGE;
            }
            mode = c;
            break;
        case 'h': fputs(usage_text, stdout); return 0;
        default:
            fprintf(stderr, "pendulum scenario: unknown option '%s' (see pendulum scenario"
                    " --help)\n", argv[optind - 1]);
            return EXIT_USAGE;
        }
    }
    if (argc - optind > 1 || (mode && optind < argc)) {
        fprintf(stderr, "pendulum scenario: unexpected argument '%s' (see pendulum scenario"
                " --help)\n", argv[argc - 1]);
        return EXIT_USAGE;
    }
    if (optind < argc) return print_example(argv[optind]);
    int rc;
    switch (mode) {
    case 'k':     rc = print_keys(); break;
    case 'l':     rc = list_examples(); break;
    case OPT_MAN: rc = print_man(); break;
    default:      rc = print_default(); break;
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "pendulum scenario: cannot write the output: %s\n", strerror(errno));
        return EXIT_USAGE;
    }
    return rc;
}
