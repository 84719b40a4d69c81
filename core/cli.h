/* The command-line front end: one function per command (docs/cli.md). */
#ifndef SD_CLI_H
#define SD_CLI_H

#include "loader.h"
#include "pipeline.h"
#include <signal.h>
#include <stddef.h>

enum {
  EXIT_OK = 0,
  EXIT_RUN_FAILED = 1,
  EXIT_USAGE = 2,
  EXIT_INVALID = 3,
  EXIT_MODULE = 4,
  EXIT_IO = 5,
  EXIT_INTERRUPTED = 130
};

typedef struct sd_cli {
  const char *command, *file, *summary, *restart, *module_name;
  const char **sets; /* --set KEY=VALUE, and --unset KEY as "~KEY", in command-line order */
  size_t n_sets;
  char **unset_texts; /* the "~KEY" strings (owned) */
  size_t n_unset_texts;
  const char **module_dirs;
  size_t n_module_dirs;
  int quiet, threads;
  const char *metrics_tsv; /* --metrics-tsv FILE: metrics as name<TAB>value<TAB>unit */
  /* sweep and study */
  const char **vary; /* "key=v1,v2,..." */
  size_t n_vary;
  const char *metric, *table;
  double reference;
  int has_reference, jobs;
} sd_cli;

/* Set by SIGINT/SIGTERM: stop after the current step. */
extern volatile sig_atomic_t sd_cli_interrupted;

void sd_cli_catalogue(sd_loader *l, sd_module_catalogue *cat);
int sd_cli_modules(sd_loader *l, const char *name);
/* run = 0: check only. */
int sd_cli_run(const sd_cli *c, sd_loader *l, int run);
int sd_cli_sweep(const sd_cli *c, sd_loader *l, int study);

#endif
