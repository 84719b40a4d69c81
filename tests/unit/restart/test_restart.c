/* Restart: a run that ended half-way with a checkpoint there, restarted with
 * the later end of a continuous run, goes on to it (the saved end does not
 * stop it) and equals the continuous run bit for bit in every field, pair
 * field and module state; its checkpoints go on too; a checkpoint written at
 * a run's end holds its final state. */
#include "loader.h"
#include "sd_test.h"
#include "sim.h"
#include "sim_io.h"
#include <string.h>
#include <unistd.h>

#define N_PARTICLES 300

static void make_pipeline(sd_pipeline *p, sd_module_cfg *cfg, sd_bed_particle *bed,
                          const char *ckpt, sd_loader *l) {
  memset(p, 0, sizeof *p);
  p->path = "restart-test";
  for (int a = 0; a < 3; a++) {
    p->scene.hi[a] = 1e-3;
    p->scene.boundary[a] = a < 2 ? SLSDEM_BOUNDARY_PERIODIC : SLSDEM_BOUNDARY_WALL;
  }
  p->scene.seed = 7;
  p->run.end_time = 2e-4;
  p->run.dt_max = 1e-5;
  p->run.dt_min = 1e-15;
  p->run.check_finite = 1;
  p->output.checkpoint_file = (char *)ckpt;
  p->output.checkpoint_every = 1e-4;
  for (int i = 0; i < N_PARTICLES; i++) {
    bed[i].x = 1e-3 * ((i * 37) % 100) / 100.0 + 2e-6;
    bed[i].y = 1e-3 * ((i * 61) % 100) / 100.0 + 2e-6;
    bed[i].z = 2e-5 + 1e-3 * 0.9 * (i % 7) / 7.0;
    bed[i].radius = 2.5e-5 + 1e-6 * (i % 5);
  }
  p->bed = bed;
  p->n_bed = N_PARTICLES;
  char why[1024];
  memset(cfg, 0, sizeof *cfg);
  cfg->name = "test.state";
  cfg->desc = sd_loader_get(l, "test.state", why, sizeof why);
  if (!cfg->desc)
    fprintf(stderr, "%s\n", why);
  p->modules = cfg;
  p->n_modules = 1;
}

static int same_set(const sd_field_set *a, const sd_field_set *b) {
  if (a->n != b->n || a->n_fields != b->n_fields)
    return 0;
  for (size_t k = 0; k < a->n_fields; k++) {
    size_t es = sd_field_type_size(a->fields[k].type);
    for (int c = 0; c < a->fields[k].components; c++)
      if (memcmp(a->fields[k].data[c], b->fields[k].data[c], a->n * es) != 0) {
        fprintf(stderr, "field %s[%d] differs\n", a->fields[k].name, c);
        return 0;
      }
  }
  return 1;
}

int main(int argc, char **argv) {
  if (argc < 3)
    return 2;
  const char *dirs[] = {argv[1]};
  char ckpt[4096];
  snprintf(ckpt, sizeof ckpt, "%s/restart_test.ckpt.h5", argv[2]);
  sd_loader l;
  CHECK(sd_loader_init(&l, dirs, 1) == 0);
  static sd_bed_particle bed[N_PARTICLES];
  sd_module_cfg cfg;
  sd_pipeline p;
  make_pipeline(&p, &cfg, bed, ckpt, &l);
  CHECK(cfg.desc != NULL);

  /* Run A: to the end, writing checkpoints at 1e-4 s and at its end, 2e-4 s. */
  sd_sim a;
  sd_diag d = {0};
  sd_run_output *ro = NULL;
  CHECK(sd_sim_init(&a, &p, &l, &d) == 0);
  CHECK(sd_run_output_open(&ro, &a, NULL, 0, &d) == 0);
  CHECK(sd_sim_run(&a) == 0);
  CHECK(sd_run_output_finish(ro, &a, 0, &d) == 0);
  CHECK(access(ckpt, R_OK) == 0);
  CHECK(a.step > 40 && a.neighbour_builds > 2); /* the test must exercise rebuilds */
  /* the fixture writes positions and gives no moved_at_most bound: every check reads the rows */
  CHECK(a.nb.checks_skipped == 0 && a.nb.checks_scanned > 0);

  /* Run D: the same pipeline ending at 1e-4 s, with its checkpoint there. */
  char ckpt_d[4096], ckpt_f[4096];
  snprintf(ckpt_d, sizeof ckpt_d, "%s/restart_test_d.ckpt.h5", argv[2]);
  snprintf(ckpt_f, sizeof ckpt_f, "%s/restart_test_f.ckpt.h5", argv[2]);
  unlink(ckpt_f);
  sd_sim dsim;
  sd_pipeline pd = p;
  pd.run.end_time = 1e-4;
  pd.output.checkpoint_file = ckpt_d;
  sd_run_output *rd = NULL;
  CHECK(sd_sim_init(&dsim, &pd, &l, &d) == 0);
  CHECK(sd_run_output_open(&rd, &dsim, NULL, 0, &d) == 0);
  CHECK(sd_sim_run(&dsim) == 0);
  CHECK(sd_run_output_finish(rd, &dsim, 0, &d) == 0);
  CHECK(access(ckpt_d, R_OK) == 0);

  /* Run B: restart from D's checkpoint with A's end (the saved end does not
   * stop it) and finish: the same bits as A. */
  sd_sim b;
  char ckpt_b[4096];
  snprintf(ckpt_b, sizeof ckpt_b, "%s/restart_test_b.ckpt.h5", argv[2]);
  /* its own file (the chain starts again: one at 2e-4 s, which rebuilds the
   * pair list there as A's did) */
  p.output.checkpoint_file = ckpt_b;
  sd_run_output *rb = NULL;
  CHECK(sd_sim_init(&b, &p, &l, &d) == 0);
  CHECK(sd_run_output_open(&rb, &b, NULL, 0, &d) == 0);
  CHECK(sd_sim_restart(&b, ckpt_d, &d) == 0);
  CHECK(b.t == 1e-4);
  CHECK(sd_sim_run(&b) == 0);
  CHECK(sd_run_output_finish(rb, &b, 0, &d) == 0);
  CHECK(access(ckpt_b, R_OK) == 0);
  unlink(ckpt_b);
  p.output.checkpoint_file = NULL; /* the runs below do not overwrite the files compared */
  if (d.text)
    fprintf(stderr, "%s", d.text);
  printf("ended at 1e-4 s and restarted with end 2e-4 s: t = %.9g s after %lld steps (the "
         "continuous run: %.9g s, %lld steps)\n",
         b.t, (long long)b.step, a.t, (long long)a.step);

  CHECK(a.t == b.t && a.step == b.step);
  CHECK(same_set(&a.particles.set, &b.particles.set));
  CHECK(same_set(&a.pairs.set, &b.pairs.set));
  CHECK(a.pairs.set.n > 0);
  CHECK(a.particles.next_id == b.particles.next_id);
  CHECK(a.n_metrics == 2 && b.n_metrics == 2);
  for (size_t k = 0; k < a.n_metrics && k < b.n_metrics; k++)
    CHECK(memcmp(&a.metrics[k].value, &b.metrics[k].value, sizeof(double)) == 0);

  /* A's checkpoint at its end holds its final state: a restart there ends at once. */
  {
    sd_sim e;
    CHECK(sd_sim_init(&e, &p, &l, &d) == 0);
    CHECK(sd_sim_restart(&e, ckpt, &d) == 0);
    CHECK(e.t == a.t);
    CHECK(sd_sim_run(&e) == 0);
    CHECK(e.t == a.t && e.step == a.step);
    CHECK(same_set(&a.particles.set, &e.particles.set));
    sd_sim_free(&e);
  }

  /* F goes on from D to 3e-4 s with checkpoints: the chain starts again. */
  {
    sd_sim fsim;
    sd_pipeline pf = p;
    pf.run.end_time = 3e-4;
    pf.output.checkpoint_file = ckpt_f;
    CHECK(sd_sim_init(&fsim, &pf, &l, &d) == 0);
    sd_run_output *rf = NULL;
    CHECK(sd_run_output_open(&rf, &fsim, NULL, 0, &d) == 0);
    CHECK(sd_sim_restart(&fsim, ckpt_d, &d) == 0);
    CHECK(sd_sim_run(&fsim) == 0);
    CHECK(sd_run_output_finish(rf, &fsim, 0, &d) == 0);
    CHECK(fsim.t == 3e-4);
    CHECK(access(ckpt_f, R_OK) == 0);
    sd_sim_free(&fsim);
  }
  sd_sim_free(&dsim);
  unlink(ckpt_d);
  unlink(ckpt_f);

  /* A checkpoint from another pipeline (a field missing) is refused with a message. */
  sd_sim c;
  sd_pipeline q = p;
  q.n_modules = 0;
  sd_diag d2 = {0};
  CHECK(sd_sim_init(&c, &q, &l, &d2) == 0);
  CHECK(sd_sim_restart(&c, ckpt, &d2) != 0);
  CHECK(d2.text && strstr(d2.text, ckpt));
  sd_sim_free(&c);
  sd_diag_free(&d2);

  unlink(ckpt);
  sd_sim_free(&a);
  sd_sim_free(&b);
  sd_diag_free(&d);
  sd_loader_free(&l);
  return sd_test_finish("unit_restart");
}
