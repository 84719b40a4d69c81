/* Valid pipelines: defaults, bed groups, hatch rasterisation, includes and
 * --set overrides, checked against values computed independently here. */
#include "fake_catalogue.h"
#include "pipeline.h"
#include "pipeline_internal.h"
#include "sd_test.h"

#include <string.h>
#include <sys/stat.h>

#define DIR "pipeline_scratch"

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  CHECK(f != NULL);
  if (!f)
    return;
  fputs(text, f);
  fclose(f);
}

static int load(const char *path, const char *yaml, const char *const *set, size_t n_set,
                sd_pipeline *p) {
  sd_diag d = {0};
  int r = sd_pipeline_load_string(path, yaml, strlen(yaml), set, n_set, &fake_catalogue, p, &d);
  if (r)
    fprintf(stderr, "unexpected errors:\n%s", d.text ? d.text : "");
  sd_diag_free(&d);
  return r;
}

static const sd_param_value *param(const sd_pipeline *p, const char *module, const char *name) {
  for (size_t k = 0; k < p->n_modules; k++)
    if (!strcmp(p->modules[k].name, module))
      for (size_t j = 0; j < p->modules[k].n_params; j++)
        if (!strcmp(p->modules[k].params[j].name, name))
          return &p->modules[k].params[j];
  return NULL;
}

static double prop(const sd_pipeline *p, const char *mat, const char *key) {
  int32_t m = sd_pipeline_material_index(p, mat);
  if (m < 0)
    return NAN;
  for (size_t j = 0; j < p->materials[m].n; j++)
    if (!strcmp(p->materials[m].keys[j], key))
      return p->materials[m].values[j];
  return NAN;
}

#define HEAD                                                                                       \
  "slsdem: 1\n"                                                                                    \
  "scene:\n"                                                                                       \
  "  domain: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}\n"                                    \
  "  materials:\n"                                                                                 \
  "    pa12: {density: 1000, heat_capacity: 2000, conductivity: 0.2}\n"

static void defaults_filled(void) {
  const char *y = HEAD "modules:\n  conduction.contact: {integrator: implicit}\n"
                       "  diagnostics.none:\n"
                       "run: {end_time: 0.5}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  CHECK(p.schema_version == 1);
  CHECK(p.scene.boundary[0] == SLSDEM_BOUNDARY_PERIODIC);
  CHECK(p.scene.boundary[1] == SLSDEM_BOUNDARY_PERIODIC);
  CHECK(p.scene.boundary[2] == SLSDEM_BOUNDARY_WALL);
  CHECK(p.scene.ambient_temperature == 293.15);
  CHECK(p.initial_temperature == 293.15);
  CHECK(p.scene.gravity[0] == 0 && p.scene.gravity[2] == -9.81);
  CHECK(p.scene.hi[0] == 1.0e-3);
  CHECK(p.run.end_time == 0.5);
  CHECK(p.run.dt_max == 0.5); /* defaults to end_time */
  CHECK(p.run.dt_min == 1e-12);
  CHECK(p.run.seed == 1 && p.scene.seed == 1);
  CHECK(p.run.threads == 0 && p.run.max_retries == 6 && p.run.check_finite == 1);
  CHECK(p.output.file == NULL && p.output.xdmf == 1);
  CHECK(!p.laser.present && p.n_bed == 0 && p.n_layers == 0);
  CHECK(p.n_modules == 2);
  if (p.n_modules == 2) {
    const sd_module_cfg *m = &p.modules[0];
    CHECK(m->desc == &fake_conduction);
    CHECK(m->n_params == fake_conduction.n_params);
    for (size_t k = 0; k < m->n_params && k < fake_conduction.n_params; k++)
      CHECK(!strcmp(m->params[k].name, fake_conduction.params[k].name)); /* descriptor order */
    CHECK(p.modules[1].n_params == 0 && p.modules[1].desc == &fake_empty);
  }
  const sd_param_value *v = param(&p, "conduction.contact", "integrator");
  CHECK(v && v->given && !strcmp(v->text, "implicit"));
  CHECK(v && v->mark.line == 7 && v->mark.col == 36);
  v = param(&p, "conduction.contact", "scale");
  CHECK(v && !v->given && !strcmp(v->text, "1.0") && v->real == 1.0);
  v = param(&p, "conduction.contact", "substeps");
  CHECK(v && v->integer == 4 && v->real == 4);
  v = param(&p, "conduction.contact", "verbose");
  CHECK(v && v->integer == 0 && !strcmp(v->text, "false"));
  v = param(&p, "conduction.contact", "label");
  CHECK(v && !strcmp(v->text, "cc"));
  /* material properties: given ones kept, module defaults filled */
  CHECK(prop(&p, "pa12", "conductivity") == 0.2);
  CHECK(prop(&p, "pa12", "emissivity") == 0.9);
  CHECK(prop(&p, "pa12", "contact_resistance") == 0);
  CHECK(p.n_files == 1 && !strcmp(p.files[0], DIR "/p.yaml") && !strcmp(p.path, DIR "/p.yaml"));
  CHECK(p.text && !strcmp(p.text, y));
  sd_pipeline_free(&p);
  CHECK(p.path == NULL);
}

static int overlapping(const sd_pipeline *p, size_t first, size_t n) {
  for (size_t i = first; i < first + n; i++)
    for (size_t j = first; j < i; j++) {
      const sd_bed_particle *a = &p->bed[i], *b = &p->bed[j];
      double d[3] = {a->x - b->x, a->y - b->y, a->z - b->z};
      for (int k = 0; k < 3; k++) { /* minimum image on the periodic axes */
        double len = p->scene.hi[k] - p->scene.lo[k];
        if (p->scene.boundary[k] == SLSDEM_BOUNDARY_PERIODIC)
          d[k] -= len * round(d[k] / len);
      }
      double r = a->radius + b->radius;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < r * r * (1 - 1e-12))
        return 1;
    }
  return 0;
}

static int same_beds(const sd_pipeline *p, const sd_pipeline *q, size_t first, size_t n) {
  if (p->n_bed < first + n || q->n_bed < first + n)
    return 0;
  for (size_t k = first; k < first + n; k++) {
    const sd_bed_particle *a = &p->bed[k], *b = &q->bed[k];
    if (a->x != b->x || a->y != b->y || a->z != b->z || a->radius != b->radius ||
        a->material != b->material || a->temperature != b->temperature)
      return 0;
  }
  return 1;
}

static int inside(const sd_pipeline *p, const sd_bed_particle *b, const double lo[3],
                  const double hi[3]) {
  double c[3] = {b->x, b->y, b->z};
  for (int k = 0; k < 3; k++)
    if (c[k] - b->radius < lo[k] - 1e-15 || c[k] + b->radius > hi[k] + 1e-15)
      return 0;
  (void)p;
  return 1;
}

static void beds(void) {
  write_file(DIR "/bed.csv", "x,y,z,r,material\n"
                             "# a comment\n"
                             "1.0e-4, 1.0e-4, 1.0e-4, 2.0e-5, glass\n"
                             "2.0e-4,2.0e-4,2.0e-4,3.0e-5\r\n"
                             "\n"
                             "3.0e-4, 3.0e-4, 3.0e-4, 3.5e-5, pa12\n");
  const char *y =
      HEAD "    glass: {density: 2500}\n"
           "  initial_temperature: 400\n"
           "  bed:\n"
           "    - lattice: {material: pa12, radius: 5.0e-5, spacing: 1.0e-4,\n"
           "                region: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 4.0e-4]}}\n"
           "    - random: {material: glass, radius: {min: 2.0e-5, max: 4.0e-5}, count: 300,\n"
           "               region: {min: [0, 0, 5.0e-4], max: [1.0e-3, 1.0e-3, 1.0e-3]}}\n"
           "      temperature: 450\n"
           "    - particles: [[5.0e-4, 5.0e-4, 4.5e-4, 1.0e-5, glass], [6.0e-4, 5.0e-4, 4.5e-4, "
           "1.0e-5]]\n"
           "      material: pa12\n"
           "    - csv: {file: bed.csv, material: pa12}\n"
           "run: {end_time: 1, seed: 7}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  /* lattice: (L - 2r)/s + 1 = (1e-3 - 1e-4)/1e-4 + 1 = 10 per axis on x, y;
   * (4e-4 - 1e-4)/1e-4 + 1 = 4 on z */
  size_t n_lat = 10 * 10 * 4, n_rand = 300;
  CHECK(p.n_bed == n_lat + n_rand + 2 + 3);
  if (p.n_bed != n_lat + n_rand + 5) {
    sd_pipeline_free(&p);
    return;
  }
  double lo[3] = {0, 0, 0}, hi[3] = {1e-3, 1e-3, 4e-4};
  int ok = 1;
  for (size_t k = 0; k < n_lat; k++)
    ok &= inside(&p, &p.bed[k], lo, hi) && p.bed[k].radius == 5e-5 && p.bed[k].material == 0 &&
          p.bed[k].temperature == 400;
  CHECK(ok);
  CHECK_NEAR(p.bed[0].x, 5e-5, 1e-18);
  CHECK_NEAR(p.bed[n_lat - 1].z, 3.5e-4, 1e-18);
  CHECK(!overlapping(&p, 0, n_lat));
  double rlo[3] = {0, 0, 5e-4}, rhi[3] = {1e-3, 1e-3, 1e-3};
  ok = 1;
  for (size_t k = n_lat; k < n_lat + n_rand; k++)
    ok &= inside(&p, &p.bed[k], rlo, rhi) && p.bed[k].radius >= 2e-5 && p.bed[k].radius <= 4e-5 &&
          p.bed[k].material == 1 && p.bed[k].temperature == 450;
  CHECK(ok);
  CHECK(!overlapping(&p, 0, p.n_bed)); /* the inline and CSV ones sit in gaps too */
  const sd_bed_particle *b = &p.bed[n_lat + n_rand];
  CHECK(b[0].material == 1 && b[1].material == 0 && b[1].x == 6e-4 && b[0].radius == 1e-5);
  const sd_bed_particle *c = &p.bed[n_lat + n_rand + 2];
  CHECK(c[0].material == 1 && c[1].material == 0 && c[2].material == 0);
  CHECK(c[1].x == 2e-4 && c[1].radius == 3e-5 && c[2].radius == 3.5e-5);
  CHECK(p.n_files == 2 && !strcmp(p.files[1], DIR "/bed.csv"));

  /* deterministic from run.seed: the same seed gives the same bed, another
   * seed another one */
  sd_pipeline q;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &q) == 0);
  CHECK(q.n_bed == p.n_bed && same_beds(&p, &q, 0, p.n_bed));
  sd_pipeline_free(&q);
  const char *seed[] = {"run.seed=8"};
  CHECK(load(DIR "/p.yaml", y, seed, 1, &q) == 0);
  CHECK(q.n_bed == p.n_bed && same_beds(&p, &q, 0, n_lat) && !same_beds(&p, &q, n_lat, n_rand));
  sd_pipeline_free(&q);
  sd_pipeline_free(&p);
}

/* A dense random fill across periodic x/y: the overlap test must use the
 * minimum image. */
static void random_periodic(void) {
  const char *y = HEAD "  bed:\n    - random: {material: pa12, radius: 5.0e-5, count: 500}\n"
                       "run: {end_time: 1}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  /* solid fraction 500 * 4/3 pi (5e-5)^3 / 1e-9 = 0.26, below the ~0.38
   * where random sequential addition jams */
  CHECK(p.n_bed == 500);
  CHECK(!overlapping(&p, 0, p.n_bed));
  sd_pipeline_free(&p);
}

static double total_length(const sd_pipeline *p) {
  double s = 0;
  for (size_t k = 0; k < p->laser.n_vectors; k++) {
    const sd_scan_vector *v = &p->laser.vectors[k];
    s += hypot(v->x1 - v->x0, v->y1 - v->y0);
  }
  return s;
}

static void hatch(void) {
  /* rectangle 1 mm x 0.5 mm, spacing 0.1 mm: lines at y = 0.05 .. 0.45 mm
   * -> 5 lines of 1 mm; at 1 m/s with jump speed 2 m/s the serpentine
   * jumps are 0.1 mm each -> 4 x 0.05 ms off. */
  const char *y =
      HEAD "process:\n  laser:\n    diameter_1e2: 1.0e-4\n"
           "    hatch:\n"
           "      - {rectangle: {min: [0, 0], max: [1.0e-3, 5.0e-4]}, spacing: 1.0e-4,\n"
           "         speed: 1.0, power: 10, jump_speed: 2.0, start: 0.01, layer: -1}\n"
           "      - {polygon: [[0, 0], [1.0e-3, 0], [0, 1.0e-3]], spacing: 1.0e-4,\n"
           "         speed: 2.0, power: 5, alternate: false}\n"
           "run: {end_time: 1}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  CHECK(p.laser.present && p.laser.w == 5e-5 && !strcmp(p.laser.given_as, "diameter_1e2"));
  /* triangle legs a = b = 1 mm: line k at y_k = (k + 1/2) h has length
   * a (1 - y_k / b); 10 lines, total a sum_k (1 - (k + 1/2)/10) = 5 a */
  CHECK(p.laser.n_vectors == 5 + 10);
  if (p.laser.n_vectors == 15) {
    const sd_scan_vector *v = p.laser.vectors;
    CHECK_NEAR(v[0].t0, 0.01, 1e-15);
    CHECK_NEAR(v[0].y0, 0.5e-4, 1e-18);
    CHECK(v[0].x0 == 0 && v[0].x1 == 1e-3 && v[1].x0 == 1e-3 && v[1].x1 == 0); /* alternating */
    CHECK_NEAR(v[4].t1, 0.01 + 5e-3 + 4 * 0.5e-4, 1e-15);
    CHECK_NEAR(v[1].t0 - v[0].t1, 0.5e-4, 1e-15);
    CHECK(v[0].power == 10 && v[0].layer == -1);
    /* the triangle starts when the rectangle ends (no start given), no jump time */
    CHECK(v[5].t0 == v[4].t1);
    double len = 0;
    for (int k = 5; k < 15; k++) {
      CHECK(v[k].x0 < v[k].x1); /* not alternating */
      CHECK_NEAR(v[k].x1 - v[k].x0, 1e-3 * (1 - (k - 5 + 0.5) / 10), 1e-18);
      len += v[k].x1 - v[k].x0;
      if (k > 5)
        CHECK(v[k].t0 == v[k - 1].t1);
    }
    CHECK_NEAR(len, 5e-3, 1e-17);
    CHECK_NEAR(v[14].t1 - v[5].t0, 5e-3 / 2.0, 1e-15);
    CHECK_NEAR(total_length(&p), 10e-3, 1e-17);
  }
  sd_pipeline_free(&p);

  /* the rasteriser directly: a rectangle turned 90 degrees gives lines
   * along y; width 1 mm / 0.25 mm = 4 lines of 0.5 mm */
  double rect[] = {0, 0, 1e-3, 0, 1e-3, 5e-4, 0, 5e-4}, seg[4 * 8];
  size_t n = sd_hatch_polygon(rect, 4, 2.5e-4, 90, 1, seg, 8);
  CHECK(n == 4);
  for (size_t k = 0; k < n && k < 8; k++) {
    CHECK_NEAR(fabs(seg[4 * k + 3] - seg[4 * k + 1]), 5e-4, 1e-18);
    CHECK_NEAR(seg[4 * k + 2] - seg[4 * k], 0, 1e-18);
  }
  /* a concave "U": two segments per line in the arms */
  double u[] = {0, 0, 3, 0, 3, 3, 2, 3, 2, 1, 1, 1, 1, 3, 0, 3};
  n = sd_hatch_polygon(u, 8, 1, 0, 1, seg, 8);
  CHECK(n == 1 + 2 + 2); /* y = 0.5: one line of 3; y = 1.5, 2.5: two of 1 */
  double sum = 0;
  for (size_t k = 0; k < n && k < 8; k++)
    sum += fabs(seg[4 * k + 2] - seg[4 * k]);
  CHECK_NEAR(sum, 3 + 4 * 1, 1e-12);
}

static void laser_sizes_and_path(void) {
  const char *y =
      HEAD "process:\n"
           "  layers:\n    - {time: 0, thickness: 3.0e-4, material: pa12}\n"
           "    - {time: 1.0, count: 500, material: pa12, temperature: 430}\n"
           "  laser:\n    truncation_radius: 2.146e-4\n    wavelength: 10.6e-6\n"
           "    path:\n"
           "      - {from: [0, 0], to: [3.0e-3, 4.0e-3], speed: 5, power: 10, layer: 1}\n"
           "      - {from: [0, 0], to: [1.0e-3, 0], speed: 1, power: 2, start: 2.0e-3}\n"
           "run: {end_time: 2}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  CHECK_NEAR(p.laser.w, 1e-4, 1e-18);
  CHECK(!strcmp(p.laser.given_as, "truncation_radius") && p.laser.wavelength == 10.6e-6);
  CHECK(p.n_layers == 2);
  if (p.n_layers == 2) {
    CHECK(p.layers[0].thickness == 3e-4 && p.layers[0].count == 0);
    CHECK(p.layers[0].temperature == 293.15);
    CHECK(p.layers[1].count == 500 && p.layers[1].time == 1.0 && p.layers[1].temperature == 430);
  }
  /* 5 mm at 5 m/s from t = 0 (no start: the first begins at 0) -> [0, 1 ms] */
  CHECK(p.laser.n_vectors == 2);
  if (p.laser.n_vectors == 2) {
    CHECK(p.laser.vectors[0].t0 == 0 && p.laser.vectors[0].layer == 1);
    CHECK_NEAR(p.laser.vectors[0].t1, 1e-3, 1e-18);
    CHECK(p.laser.vectors[1].t0 == 2e-3 && p.laser.vectors[1].t1 == 3e-3);
  }
  sd_pipeline_free(&p);
  /* given out of time order: sorted by start time */
  const char *y2 =
      HEAD "process:\n  laser:\n    w: 5.0e-5\n    path:\n"
           "      - {from: [0, 0], to: [3.0e-3, 4.0e-3], speed: 5, power: 10, start: 1.0}\n"
           "      - {from: [0, 0], to: [1.0e-3, 0], speed: 1, power: 2, start: 0}\n"
           "      - {from: [1.0e-3, 0], to: [2.0e-3, 0], speed: 1, power: 3}\n"
           "run: {end_time: 2}\n";
  CHECK(load(DIR "/p.yaml", y2, NULL, 0, &p) == 0);
  CHECK(p.laser.n_vectors == 3 && !strcmp(p.laser.given_as, "w_1e2_radius"));
  if (p.laser.n_vectors == 3) { /* sorted by start time */
    CHECK(p.laser.vectors[0].power == 2 && p.laser.vectors[0].t1 == 1e-3);
    CHECK(p.laser.vectors[1].power == 3 && p.laser.vectors[1].t0 == 1e-3);
    CHECK_NEAR(p.laser.vectors[1].t1, 2e-3, 1e-18);
    CHECK(p.laser.vectors[2].power == 10 && p.laser.vectors[2].t0 == 1.0);
    CHECK_NEAR(p.laser.vectors[2].t1, 1.0 + 5e-3 / 5, 1e-15);
  }
  sd_pipeline_free(&p);
}

static void includes(void) {
  mkdir(DIR "/sub", 0755);
  mkdir(DIR "/mats", 0755);
  write_file(DIR "/mats/base.yaml", "# base polymer\ndensity: 900\nheat_capacity: 1500\n");
  write_file(DIR "/mats/pa12.yaml", "include: base.yaml\ndensity: 930\nconductivity: 0.25\n");
  const char *y = "slsdem: 1\nscene:\n"
                  "  domain: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
                  "  materials:\n"
                  "    pa12: {include: ../mats/pa12.yaml, heat_capacity: 1800}\n"
                  "run: {end_time: 1}\n";
  sd_pipeline p;
  /* the pipeline lives in sub/: the include is relative to it, and the
   * include's own include is relative to mats/ */
  CHECK(load(DIR "/sub/p.yaml", y, NULL, 0, &p) == 0);
  CHECK(prop(&p, "pa12", "density") == 930);        /* the file overrides its include */
  CHECK(prop(&p, "pa12", "heat_capacity") == 1800); /* inline overrides the file */
  CHECK(prop(&p, "pa12", "conductivity") == 0.25);
  CHECK(p.n_files == 3);
  if (p.n_files == 3) {
    CHECK(!strcmp(p.files[1], DIR "/sub/../mats/pa12.yaml"));
    CHECK(!strcmp(p.files[2], DIR "/sub/../mats/base.yaml"));
  }
  sd_pipeline_free(&p);

  /* an error inside an included file points into that file */
  write_file(DIR "/mats/bad.yaml", "density: 930\nconductivty: 0.25\n");
  const char *yb = "slsdem: 1\nscene:\n"
                   "  domain: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
                   "  materials:\n    pa12: {include: ../mats/bad.yaml}\nrun: {end_time: 1}\n";
  sd_diag d = {0};
  CHECK(sd_pipeline_load_string(DIR "/sub/p.yaml", yb, strlen(yb), NULL, 0, &fake_catalogue, &p,
                                &d) != 0);
  CHECK(d.text && strstr(d.text, DIR "/sub/../mats/bad.yaml:2:1: error: unknown key"));
  CHECK(d.text && strstr(d.text, "did you mean 'conductivity'"));
  sd_diag_free(&d);

  /* a file that includes itself stops at the nesting limit */
  write_file(DIR "/mats/loop.yaml", "include: loop.yaml\n");
  const char *yl = "slsdem: 1\nscene:\n"
                   "  domain: {min: [0, 0, 0], max: [1.0e-3, 1.0e-3, 1.0e-3]}\n"
                   "  materials:\n    pa12: {include: ../mats/loop.yaml}\nrun: {end_time: 1}\n";
  d = (sd_diag){0};
  CHECK(sd_pipeline_load_string(DIR "/sub/p.yaml", yl, strlen(yl), NULL, 0, &fake_catalogue, &p,
                                &d) != 0);
  CHECK(d.text && strstr(d.text, "nested deeper"));
  sd_diag_free(&d);
}

static void overrides(void) {
  const char *y = HEAD "modules:\n  conduction.contact: {integrator: explicit}\n"
                       "  sintering.viscous:\n"
                       "run: {end_time: 0.5}\n";
  const char *set[] = {
      "run.end_time=2",                                 /* nested */
      "modules.conduction.contact.integrator=implicit", /* dotted module name */
      "modules.conduction.contact.scale=2.5",           /* new leaf key */
      "modules.sintering.viscous.gap_min=1.0e-9",       /* null value becomes a mapping */
      "scene.domain.max[0]=2.0e-3",                     /* [k] index */
      "scene.domain.max.1=3.0e-3",                      /* .k index */
      "scene.gravity=[0, 0, -1]",                       /* a flow value, new key */
      "outputs.frames.every=1.0e-3",                    /* new intermediate mappings */
      "scene.materials.pa12.conductivity=0.3",
  };
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, set, sizeof set / sizeof set[0], &p) == 0);
  CHECK(p.run.end_time == 2);
  const sd_param_value *v = param(&p, "conduction.contact", "integrator");
  CHECK(v && !strcmp(v->text, "implicit") && v->given);
  CHECK(v && !strcmp(v->mark.file, "--set") && v->mark.line == 2 && v->mark.col == 39);
  v = param(&p, "conduction.contact", "scale");
  CHECK(v && v->real == 2.5 && v->given);
  v = param(&p, "sintering.viscous", "gap_min");
  CHECK(v && v->real == 1e-9);
  CHECK(p.scene.hi[0] == 2e-3 && p.scene.hi[1] == 3e-3 && p.scene.hi[2] == 1e-3);
  CHECK(p.scene.gravity[2] == -1);
  CHECK(p.output.frame_every == 1e-3);
  CHECK(prop(&p, "pa12", "conductivity") == 0.3);
  sd_pipeline_free(&p);

  /* a module missing from the file is added as family.variant */
  const char *y3 = HEAD "run: {end_time: 1}\n";
  const char *set3[] = {"modules.conduction.contact.scale=3"};
  CHECK(load(DIR "/p.yaml", y3, set3, 1, &p) == 0);
  CHECK(p.n_modules == 1 && !strcmp(p.modules[0].name, "conduction.contact"));
  v = param(&p, "conduction.contact", "scale");
  CHECK(v && v->real == 3 && v->given);
  sd_pipeline_free(&p);

  /* --unset (an override "~KEY") removes a module or a key; overrides apply in
   * order, so a later --set adds it back */
  const char *y4 = HEAD "modules:\n  conduction.contact: {integrator: explicit}\n"
                        "  sintering.viscous: {gap_min: 1.0e-9}\n"
                        "run: {end_time: 0.5, dt_max: 1.0e-3}\n";
  const char *set4[] = {"~modules.conduction.contact", "~run.dt_max"};
  CHECK(load(DIR "/p.yaml", y4, set4, 2, &p) == 0);
  CHECK(p.n_modules == 1 && !strcmp(p.modules[0].name, "sintering.viscous"));
  CHECK(p.run.dt_max != 1.0e-3); /* back to its default */
  sd_pipeline_free(&p);
  const char *set5[] = {"~modules.sintering.viscous", "modules.sintering.viscous.gap_min=2.0e-9"};
  CHECK(load(DIR "/p.yaml", y4, set5, 2, &p) == 0);
  CHECK(p.n_modules == 2);
  v = param(&p, "sintering.viscous", "gap_min");
  CHECK(v && v->real == 2e-9);
  sd_pipeline_free(&p);
  /* refused: a key that is not there (the hint lists the keys), a value,
   * a list item, a key under a value */
  const char *bad_unset[][2] = {{"~modules.conduction.contcat", "keys here: conduction.contact"},
                                {"~run.end_time=1", "takes a key path, not a value"},
                                {"~scene.domain.max[0]", "cannot remove a list item"},
                                {"~run.end_time.x", "no key to remove"}};
  for (size_t k = 0; k < sizeof bad_unset / sizeof bad_unset[0]; k++) {
    sd_diag d = {0};
    CHECK(sd_pipeline_load_string(DIR "/p.yaml", y4, strlen(y4), &bad_unset[k][0], 1,
                                  &fake_catalogue, &p, &d) != 0);
    CHECK(d.text && strstr(d.text, "--unset:1:") && strstr(d.text, bad_unset[k][1]));
    if (!(d.text && strstr(d.text, bad_unset[k][1])))
      fprintf(stderr, "unset case %zu: %s\n", k, d.text ? d.text : "(no message)");
    sd_diag_free(&d);
  }

  /* overrides on an empty document build it */
  const char *set2[] = {"slsdem=1", "scene.domain={min: [0, 0, 0], max: [1, 1, 1]}",
                        "run.end_time=1"};
  CHECK(load(DIR "/p.yaml", "", set2, 3, &p) == 0);
  CHECK(p.scene.hi[2] == 1 && p.run.end_time == 1);
  sd_pipeline_free(&p);
}

static void outputs(void) {
  mkdir(DIR "/out", 0755);
  const char *y =
      HEAD "modules:\n  conduction.contact: {}\n"
           "outputs:\n  file: " DIR "/out/run.h5\n"
           "  frames: {every: 1.0e-3, times: [0.5, 0.25], fields: [temperature, radius]}\n"
           "  series: {every: 1.0e-4}\n  xdmf: false\n"
           "  checkpoint: {file: " DIR "/out/run.ckpt.h5, every: 0.01}\n"
           "  summary: summary.json\n"
           "run: {end_time: 1}\n";
  sd_pipeline p;
  CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
  CHECK(p.output.file && !strcmp(p.output.file, DIR "/out/run.h5"));
  CHECK(p.output.frame_every == 1e-3 && p.output.n_frame_times == 2 &&
        p.output.frame_times[1] == 0.25);
  CHECK(p.output.n_frame_fields == 2 && !strcmp(p.output.frame_fields[0], "temperature"));
  CHECK(p.output.series_every == 1e-4 && p.output.xdmf == 0);
  CHECK(p.output.checkpoint_file && p.output.checkpoint_every == 0.01);
  CHECK(p.output.summary_file && !strcmp(p.output.summary_file, "summary.json"));
  sd_pipeline_free(&p);
}

/* Every shipped material file loads through include: (all keys are
 * standard property names, all values numbers). */
static void material_files(const char *dir) {
  static const char *const names[] = {"pa12", "peek", "pc", "ss316", "ni_alloy"};
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    char y[1024];
    snprintf(y, sizeof y,
             "slsdem: 1\nscene:\n  domain: {min: [0, 0, 0], max: [1, 1, 1]}\n"
             "  materials:\n    m: {include: %s/%s.yaml}\nrun: {end_time: 1}\n",
             dir, names[k]);
    sd_pipeline p;
    CHECK(load(DIR "/p.yaml", y, NULL, 0, &p) == 0);
    CHECK(p.n_materials == 1 && p.materials[0].n >= 5);
    CHECK(prop(&p, "m", "density") > 0);
    sd_pipeline_free(&p);
  }
}

/* Without a catalogue (or with an empty one) a pipeline without modules
 * still loads, and any module is unknown. */
static void no_catalogue(void) {
  const char *y = HEAD "run: {end_time: 1}\n";
  sd_pipeline p;
  sd_diag d = {0};
  CHECK(sd_pipeline_load_string(DIR "/p.yaml", y, strlen(y), NULL, 0, NULL, &p, &d) == 0);
  CHECK(d.errors == 0 && p.n_materials == 1);
  sd_pipeline_free(&p);
  const char *ym = HEAD "modules: {conduction.contact: {}}\nrun: {end_time: 1}\n";
  CHECK(sd_pipeline_load_string(DIR "/p.yaml", ym, strlen(ym), NULL, 0, NULL, &p, &d) != 0);
  CHECK(d.errors == 1 && d.text && strstr(d.text, ":6:11: error: unknown module"));
  sd_diag_free(&d);
  CHECK(sd_pipeline_load_string(DIR "/p.yaml", NULL, 0, NULL, 0, NULL, &p, &d) != 0);
  CHECK(d.text && strstr(d.text, "p.yaml:1:1: error: the pipeline is empty"));
  sd_diag_free(&d);
}

int main(int argc, char **argv) {
  mkdir(DIR, 0755);
  if (argc > 1)
    material_files(argv[1]);
  defaults_filled();
  beds();
  random_periodic();
  hatch();
  laser_sizes_and_path();
  includes();
  overrides();
  outputs();
  no_catalogue();
  return sd_test_finish("unit_pipeline");
}
