/* slsdem run / check: validate a pipeline, then run it with its outputs. */
#include "cli.h"
#include "sim.h"
#include "sim_io.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

volatile sig_atomic_t sd_cli_interrupted;
static void on_signal(int sig) {
  (void)sig;
  sd_cli_interrupted = 1;
}

/* The module catalogue handed to the pipeline loader. */
static const slsdem_module_descriptor *catalogue_lookup(void *user, const char *name, char *why,
                                                        size_t why_len) {
  return sd_loader_get(user, name, why, why_len);
}

void sd_cli_catalogue(sd_loader *l, sd_module_catalogue *cat) {
  cat->user = l;
  cat->lookup = catalogue_lookup;
  cat->names = (const char *const *)l->names;
  cat->n_names = l->n_names;
}

/* ---------- progress ---------- */

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run_with_progress(sd_sim *s, int show) {
  double w0 = wall_now(), last = w0;
  int64_t step0 = s->step;
  double t0 = s->t, end = s->pipe->run.end_time;
  int rc = 0;
  while (!s->finished) {
    if (sd_cli_interrupted) {
      s->interrupted = 1;
      break;
    }
    double ws = wall_now();
    rc = sd_sim_step(s);
    s->wall_total += wall_now() - ws;
    if (rc)
      break;
    double w = wall_now();
    if (show && w - last > 0.5) {
      last = w;
      double frac = end > t0 ? (s->t - t0) / (end - t0) : 1.0;
      double rate = (double)(s->step - step0) / (w - w0);
      double eta = frac > 0 ? (w - w0) * (1 - frac) / frac : 0;
      fprintf(stderr, "\r  t = %.6g s  %5.1f %%  %.3g steps/s  ETA %.0f s   ", s->t, 100 * frac,
              rate, eta);
    }
  }
  if (show)
    fprintf(stderr, "\r%70s\r", "");
  if (rc == 0 && s->finished)
    rc = sd_sim_finish(s);
  return rc;
}

static void print_diag(const sd_diag *d) {
  if (d->text)
    fputs(d->text, stderr);
}

int sd_cli_run(const sd_cli *c, sd_loader *l, int run) {
  if (!c->file) {
    fprintf(stderr, "slsdem: %s needs a pipeline file (see slsdem --help)\n", c->command);
    return EXIT_USAGE;
  }
  sd_module_catalogue cat;
  sd_cli_catalogue(l, &cat);
  sd_pipeline p;
  sd_diag d = {0};
  if (sd_pipeline_load(c->file, c->sets, c->n_sets, &cat, &p, &d) != 0) {
    print_diag(&d);
    fprintf(stderr, "slsdem: %s: %d error(s); nothing was run\n", c->file, d.errors);
    sd_diag_free(&d);
    return EXIT_INVALID;
  }
  if (!run) {
    printf("%s: valid (%zu modules, %zu particles, %zu scan vectors, %zu layers)\n", c->file,
           p.n_modules, p.n_bed, p.laser.n_vectors, p.n_layers);
    sd_pipeline_free(&p);
    sd_diag_free(&d);
    return EXIT_OK;
  }
  if (c->threads > 0)
    p.run.threads = c->threads;
  sd_sim s;
  int status = EXIT_OK;
  int rc = sd_sim_init(&s, &p, l, &d);
  if (rc != 0) {
    print_diag(&d);
    fprintf(stderr, "slsdem: %s: the run could not start; nothing was written\n", c->file);
    status = EXIT_RUN_FAILED;
    goto done_sim;
  }
  s.quiet = c->quiet;
  if (c->restart && (rc = sd_sim_restart(&s, c->restart, &d)) != 0) {
    print_diag(&d);
    status = EXIT_INVALID;
    goto done_sim;
  }
  sd_run_output *ro = NULL;
  if ((rc = sd_run_output_open(&ro, &s, c->sets, c->n_sets, &d)) != 0) {
    print_diag(&d);
    status = EXIT_IO;
    goto done_sim;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  rc = run_with_progress(&s, !c->quiet && isatty(STDERR_FILENO));
  int finish_status = rc != 0 ? 1 : s.interrupted ? 2 : 0;
  int rc_out = sd_run_output_finish(ro, &s, finish_status, &d);
  if (rc) {
    status = EXIT_RUN_FAILED;
  } else if (s.interrupted) {
    status = EXIT_INTERRUPTED;
    fprintf(stderr, "slsdem: interrupted at t = %.9g s (step %lld); the last checkpoint is kept\n",
            s.t, (long long)s.step);
  } else if (rc_out) {
    status = EXIT_IO;
  }
  if (c->summary || p.output.summary_file) {
    const char *sp = c->summary ? c->summary : p.output.summary_file;
    if (sd_summary_write(&s, sp, status, &d) != 0 && status == EXIT_OK)
      status = EXIT_IO;
  }
  if (c->metrics_tsv) {
    FILE *f = fopen(c->metrics_tsv, "w");
    if (f) {
      fprintf(f, "status\t%d\t1\nsteps\t%lld\t1\nwall_time\t%.9g\ts\nsimulated_time\t%.17g\ts\n",
              status, (long long)s.step, s.wall_total, s.t);
      fprintf(f,
              "neighbour_builds\t%lld\t1\nneighbour_checks_scanned\t%lld\t1\n"
              "neighbour_checks_skipped\t%lld\t1\n",
              (long long)s.neighbour_builds, (long long)s.nb.checks_scanned,
              (long long)s.nb.checks_skipped);
      for (size_t k = 0; k < s.n_metrics; k++)
        fprintf(f, "%s\t%.17g\t%s\n", s.metrics[k].name, s.metrics[k].value, s.metrics[k].unit);
      for (size_t k = 0; k < s.n_ledger; k++)
        fprintf(f, "ledger.%s\t%.17g\tJ\n", s.ledger[k].name, s.ledger[k].value);
      if (fclose(f) != 0 && status == EXIT_OK)
        status = EXIT_IO;
    } else if (status == EXIT_OK) {
      status = EXIT_IO;
    }
  }
  print_diag(&d);
  if (status == EXIT_OK && !c->quiet) {
    printf("%s: done, t = %.9g s in %lld steps, %zu particles, %.3f s wall\n", c->file, s.t,
           (long long)s.step, s.particles.set.n, s.wall_total);
    for (size_t k = 0; k < s.n_metrics; k++)
      printf("  %-48s %.9g %s\n", s.metrics[k].name, s.metrics[k].value, s.metrics[k].unit);
  }
done_sim:
  sd_sim_free(&s);
  sd_pipeline_free(&p);
  sd_diag_free(&d);
  return status;
}
