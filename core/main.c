/* slsdem: the command line.
 *
 *   slsdem run FILE [options]      validate, then run a pipeline
 *   slsdem check FILE [options]    validate only (runs no module code)
 *   slsdem modules [NAME]          list modules, or print one module's schema
 *   slsdem --version
 *
 * Exit codes (docs/cli.md): 0 success; 1 the run failed (a module's fatal
 * error, a non-finite value, a step below dt_min); 2 command-line usage;
 * 3 the pipeline is invalid (nothing was run or written); 4 a module was
 * refused or not found; 5 an output file could not be written; 130 the run
 * was interrupted (the last checkpoint is kept, the output stays partial).
 */
#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f) {
  fprintf(f,
          "usage: slsdem run FILE [--set KEY=VALUE]... [--unset KEY]... [--module-path DIR]... "
          "[--summary FILE.json]\n"
          "                       [--restart CHECKPOINT] [--threads N] [--quiet] [--metrics-tsv "
          "FILE]\n"
          "       slsdem check FILE [--set KEY=VALUE]... [--unset KEY]... [--module-path DIR]...\n"
          "       slsdem modules [NAME] [--module-path DIR]...\n"
          "       slsdem sweep FILE --vary KEY=V1,V2,... [--vary ...] [--jobs N] [--table "
          "OUT.csv] [run options]\n"
          "       slsdem study FILE --vary KEY=V1,V2,... --metric NAME [--reference VALUE] "
          "[--jobs N] [--table OUT.csv]\n"
          "       slsdem --version\n"
          "Exit codes: 0 ok, 1 run failed, 2 usage, 3 invalid pipeline, 4 module refused,\n"
          "5 output not writable, 130 interrupted.\n");
}

static void cli_free(sd_cli *c) {
  for (size_t k = 0; k < c->n_unset_texts; k++)
    free(c->unset_texts[k]);
  free(c->unset_texts);
  free(c->sets);
  free(c->module_dirs);
  free(c->vary);
}

static int parse_args(int argc, char **argv, sd_cli *c) {
  memset(c, 0, sizeof *c);
  c->sets = calloc((size_t)argc, sizeof *c->sets);
  c->module_dirs = calloc((size_t)argc, sizeof *c->module_dirs);
  c->vary = calloc((size_t)argc, sizeof *c->vary);
  c->unset_texts = calloc((size_t)argc, sizeof *c->unset_texts);
  if (!c->sets || !c->module_dirs || !c->vary || !c->unset_texts)
    return -1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
#define NEED_VALUE                                                                                 \
  if (i + 1 >= argc) {                                                                             \
    fprintf(stderr, "slsdem: %s needs a value\n", a);                                              \
    return -1;                                                                                     \
  }
    if (!strcmp(a, "--set")) {
      NEED_VALUE c->sets[c->n_sets++] = argv[++i];
    } else if (!strncmp(a, "--set=", 6)) {
      c->sets[c->n_sets++] = a + 6;
    } else if (!strcmp(a, "--unset") || !strncmp(a, "--unset=", 8)) {
      const char *key = a[7] == '=' ? a + 8 : NULL;
      if (!key) {
        NEED_VALUE key = argv[++i];
      }
      /* an override that removes a key: "~KEY" (pipeline_override.c) */
      char *text = malloc(strlen(key) + 2);
      if (!text)
        return -1;
      text[0] = '~';
      strcpy(text + 1, key);
      c->unset_texts[c->n_unset_texts++] = text;
      c->sets[c->n_sets++] = text;
    } else if (!strcmp(a, "--module-path")) {
      NEED_VALUE c->module_dirs[c->n_module_dirs++] = argv[++i];
    } else if (!strcmp(a, "--summary")) {
      NEED_VALUE c->summary = argv[++i];
    } else if (!strcmp(a, "--restart")) {
      NEED_VALUE c->restart = argv[++i];
    } else if (!strcmp(a, "--metrics-tsv")) {
      NEED_VALUE c->metrics_tsv = argv[++i];
    } else if (!strcmp(a, "--vary")) {
      NEED_VALUE c->vary[c->n_vary++] = argv[++i];
    } else if (!strcmp(a, "--metric")) {
      NEED_VALUE c->metric = argv[++i];
    } else if (!strcmp(a, "--table")) {
      NEED_VALUE c->table = argv[++i];
    } else if (!strcmp(a, "--reference")) {
      NEED_VALUE c->reference = atof(argv[++i]);
      c->has_reference = 1;
    } else if (!strcmp(a, "--jobs") || !strcmp(a, "-j")) {
      NEED_VALUE c->jobs = atoi(argv[++i]);
    } else if (!strcmp(a, "--threads")) {
      NEED_VALUE c->threads = atoi(argv[++i]);
    } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
      c->quiet = 1;
    } else if (!strcmp(a, "--version") || !strcmp(a, "--help") || !strcmp(a, "-h")) {
      c->command = a;
    } else if (a[0] == '-') {
      fprintf(stderr, "slsdem: unknown option '%s'\n", a);
      return -1;
    } else if (!c->command) {
      c->command = a;
    } else if (!c->file) {
      c->file = a;
    } else {
      fprintf(stderr, "slsdem: unexpected argument '%s'\n", a);
      return -1;
    }
#undef NEED_VALUE
  }
  return 0;
}

int main(int argc, char **argv) {
  sd_cli c;
  if (parse_args(argc, argv, &c) != 0) {
    usage(stderr);
    cli_free(&c);
    return EXIT_USAGE;
  }
  int status;
  if (!c.command || !strcmp(c.command, "--help") || !strcmp(c.command, "-h") ||
      !strcmp(c.command, "help")) {
    usage(c.command ? stdout : stderr);
    status = c.command ? EXIT_OK : EXIT_USAGE;
  } else if (!strcmp(c.command, "--version")) {
    printf("slsdem %s (module ABI %d.%d)\n", SLSDEM_VERSION, SLSDEM_ABI_MAJOR, SLSDEM_ABI_MINOR);
    status = EXIT_OK;
  } else {
    sd_loader l;
    if (sd_loader_init(&l, c.module_dirs, c.n_module_dirs) != 0) {
      fprintf(stderr, "slsdem: out of memory\n");
      status = EXIT_RUN_FAILED;
    } else {
      if (!strcmp(c.command, "modules"))
        status = sd_cli_modules(&l, c.file);
      else if (!strcmp(c.command, "run"))
        status = sd_cli_run(&c, &l, 1);
      else if (!strcmp(c.command, "check"))
        status = sd_cli_run(&c, &l, 0);
      else if (!strcmp(c.command, "sweep"))
        status = sd_cli_sweep(&c, &l, 0);
      else if (!strcmp(c.command, "study"))
        status = sd_cli_sweep(&c, &l, 1);
      else {
        fprintf(stderr, "slsdem: unknown command '%s'\n", c.command);
        usage(stderr);
        status = EXIT_USAGE;
      }
      sd_loader_free(&l);
    }
  }
  cli_free(&c);
  return status;
}
