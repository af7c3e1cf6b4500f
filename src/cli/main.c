/* main.c: the setae command line, a thin client of libsetae: it dispatches to the commands
 * (run.c, compare.c, material_fit.c, scene_fit.c, sweep.c, formulas.c), which share common.c
 * and figures.c. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "setae/version.h"

extern char **environ;

static const char *usage_main =
    "usage: setae COMMAND [ARGS]\n"
    "\n"
    "Viscoelastic adhesive contact of a rigid punch with a fibrillar (Winkler-type) surface.\n"
    "\n"
    "commands:\n"
    "  run FILE [--out CSV] [--rtol X] [--pressure-at T1,T2,... --pressure-out CSV]\n"
    "           [--method M] [--linalg L] [--pillars-at T1,T2,... --pillars-out CSV]\n"
    "           [--format text|json]\n"
    "                                    solve the scene in FILE, print the summary\n"
    "  compare SCENE MATERIAL... [--out-dir DIR]\n"
    "                                    run SCENE once per material file, tabulate and chart\n"
    "  material fit DATA.csv --out MATERIAL.ini [--terms N|auto] [--plot PNG] [--units LIST]\n"
    "                                    fit a Prony material to E(t) or E', E'' (DMA) data\n"
    "  fit SCENE DATA.csv [SCENE2 DATA2.csv ...] --vary KEY[,KEY...] [--start V[,V...]]\n"
    "      [--weights W] [--rtol X] [--plot PNG] [--out FITTED.ini[,...]]\n"
    "                                    fit scene parameters to force curves Q(t) or Q(delta)\n"
    "  sweep SCENE --vary KEY=SPEC [--vary ...] --out MAP.csv [--plot PNG]\n"
    "                                    run SCENE over a grid of parameters, one row per point\n"
    "  formulas SCENE [--format text|json]\n"
    "                                    the paper's closed forms, the converged answer, a verdict\n"
    "\n"
    "  help COMMAND                      the help of COMMAND (as 'setae COMMAND --help')\n"
    "  help keys                         the scene keys that sweep and fit vary\n"
    "\n"
    "options:\n"
    "  -h, --help      this help; 'setae run --help' for the run command, 'setae material\n"
    "                  --help' for the material fit\n"
    "  --version       print the version\n"
    "\n"
    "Every command takes --opt=VALUE as well as --opt VALUE, and -o FILE for its main output\n"
    "(--out; --out-dir for compare). '-o -' writes that output to standard output where it is\n"
    "one file (run, material fit, fit with one scene); the summary then goes to standard error.\n"
    "'--format json' prints a summary as one JSON object on one line: the keys of the text in\n"
    "the same order, numbers that read back as the same double, nan as null.\n";

typedef int (*command_fn)(int argc, char **argv);
static const struct {
  const char *name;
  command_fn fn;
} commands[] = {{"run", cli_run},         {"compare", cli_compare}, {"material", cli_material},
                {"fit", cli_fit},         {"sweep", cli_sweep},     {"formulas", cli_formulas}};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

/* 'setae help [COMMAND]': the command's --help text on stdout, exit 0; an unknown command is
 * one line and exit status 2. */
static int help(int argc, char **argv) {
  char b[1024];
  if (argc < 1) {
    fputs(usage_main, stdout);
    return 0;
  }
  if (argc > 1) {
    fprintf(stderr, "setae help: one command only, got '%s' too\n", ESC(b, argv[1]));
    return EXIT_INPUT;
  }
  if (!strcmp(argv[0], "help")) {
    fputs(usage_main, stdout);
    return 0;
  }
  if (!strcmp(argv[0], "keys")) { /* the keys of sweep --vary and fit --vary / --x */
    const char *kn;
    fputs("The scene keys that 'setae sweep --vary' and 'setae fit --vary' (and --x) take, as\n"
          "SECTION.KEY; whether one applies depends on the scene (a refused key says why):\n",
          stdout);
    for (size_t k = 0; (kn = setae_scene_param_name(k)) != NULL; k++) printf("  %s\n", kn);
    return 0;
  }
  for (size_t k = 0; k < NCOMMANDS; k++)
    if (!strcmp(argv[0], commands[k].name)) {
      char opt[] = "--help";
      char *av[] = {opt, NULL};
      return commands[k].fn(1, av);
    }
  fprintf(stderr, "setae help: unknown command '%s' (the commands: run, compare, material, fit, "
                  "sweep, formulas)\n", ESC(b, argv[0]));
  return EXIT_INPUT;
}


int main(int argc, char **argv) {
  char b[1024];
  if (argc < 2) {
    fputs(usage_main, stderr);
    return EXIT_INPUT;
  }
  if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
    fputs(usage_main, stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("setae %s\n", setae_version());
    return 0;
  }
  int code = -1;
  if (!strcmp(argv[1], "help")) code = help(argc - 2, argv + 2);
  for (size_t k = 0; k < NCOMMANDS && code < 0; k++)
    if (!strcmp(argv[1], commands[k].name)) code = commands[k].fn(argc - 2, argv + 2);
  if (code < 0) {
    fprintf(stderr, "setae: unknown command '%s' (see 'setae --help')\n", ESC(b, argv[1]));
    return EXIT_INPUT;
  }
  /* a summary lost on a full or closed stdout is a failure, not a success */
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "setae: cannot write the summary to standard output: %s\n", strerror(errno));
    return code ? code : EXIT_INPUT;
  }
  return code;
}
