/* slsdem modules [NAME]: list modules, or print one module's schema (gst-inspect style). */
#include "cli.h"

#include <stdio.h>
#include <string.h>

static const char *param_type_name(slsdem_param_type t) {
  switch (t) {
  case SLSDEM_PARAM_REAL:
    return "real";
  case SLSDEM_PARAM_INT:
    return "int";
  case SLSDEM_PARAM_BOOL:
    return "bool";
  case SLSDEM_PARAM_STRING:
    return "string";
  case SLSDEM_PARAM_CHOICE:
    return "choice";
  }
  return "?";
}

static const char *rate_name(slsdem_rate r) {
  return r == SLSDEM_RATE_SUBCYCLE ? "subcycle" : r == SLSDEM_RATE_SLOW ? "slow" : "macro";
}

static void print_range(const slsdem_param_spec *p) {
  if (p->type == SLSDEM_PARAM_CHOICE)
    printf("{%s}", p->choices ? p->choices : "");
  else if (p->flags & SLSDEM_PARAM_RANGED)
    printf("%s%g, %g%s", (p->flags & SLSDEM_PARAM_MIN_EXCLUSIVE) ? "(" : "[", p->min, p->max,
           (p->flags & SLSDEM_PARAM_MAX_EXCLUSIVE) ? ")" : "]");
  else
    printf("-");
}

static void print_params(const char *title, const slsdem_param_spec *ps, size_t n) {
  printf("%s (%zu):\n", title, n);
  for (size_t k = 0; k < n; k++) {
    const slsdem_param_spec *p = &ps[k];
    printf("  %-28s %-7s default %-12s range ", p->name, param_type_name(p->type),
           p->default_value ? p->default_value : "(required)");
    print_range(p);
    printf("  [%s]\n      %s\n", p->unit && *p->unit ? p->unit : "-",
           p->description ? p->description : "");
  }
}

static void print_fields(const char *title, const slsdem_field_spec *fs, size_t n) {
  printf("%s (%zu):\n", title, n);
  for (size_t k = 0; k < n; k++) {
    const slsdem_field_spec *f = &fs[k];
    char access[64] = "";
    if (f->access & SLSDEM_CREATE)
      strcat(access, "create ");
    if (f->access & SLSDEM_WRITE)
      strcat(access, "write ");
    if (f->access & SLSDEM_READ)
      strcat(access, "read ");
    if (f->access & SLSDEM_READ_OPTIONAL)
      strcat(access, "read-optional ");
    const char *type = f->type == SLSDEM_FIELD_REAL    ? "real"
                       : f->type == SLSDEM_FIELD_INT32 ? "int32"
                                                       : "int64";
    printf("  %-28s %-22s %s x%d [%s]%s%s%s\n      %s\n", f->name, access, type, f->components,
           f->unit ? f->unit : "", (f->flags & SLSDEM_FIELD_CHECKPOINT) ? " checkpointed" : "",
           (f->flags & SLSDEM_FIELD_OUTPUT) ? " output" : "",
           (f->flags & SLSDEM_FIELD_ZERO_EACH_STEP) ? " zeroed-each-step" : "",
           f->description ? f->description : "");
  }
}

int sd_cli_modules(sd_loader *l, const char *name) {
  if (!name) {
    if (l->n_names == 0) {
      printf("no modules found; search path:\n");
      for (size_t k = 0; k < l->n_dirs; k++)
        printf("  %s\n", l->dirs[k].path);
      return EXIT_OK;
    }
    int refused = 0;
    for (size_t k = 0; k < l->n_names; k++) {
      char why[2048];
      const slsdem_module_descriptor *d = sd_loader_get(l, l->names[k], why, sizeof why);
      if (d)
        printf("%-32s %-8s %s\n", d->name, d->version ? d->version : "",
               d->summary ? d->summary : "");
      else {
        printf("%-32s refused: %s\n", l->names[k], why);
        refused++;
      }
    }
    (void)refused;
    return EXIT_OK;
  }
  char why[2048];
  const slsdem_module_descriptor *d = sd_loader_get(l, name, why, sizeof why);
  if (!d) {
    fprintf(stderr, "slsdem: %s\n", why);
    const char *close = sd_did_you_mean(name, (const char *const *)l->names, l->n_names);
    if (close && strcmp(close, name) != 0)
      fprintf(stderr, "  hint: did you mean '%s'?\n", close);
    return EXIT_MODULE;
  }
  char shadowed[2048];
  sd_loader_locate(l, name, shadowed, sizeof shadowed);
  printf("%s %s — %s\n", d->name, d->version ? d->version : "", d->summary ? d->summary : "");
  printf("file: %s\n", sd_loader_path(l, name));
  if (shadowed[0])
    printf("shadows: %s\n", shadowed);
  printf("abi: %u.%u   rate: %s   flags:%s%s%s\n", d->header.abi_major, d->header.abi_minor,
         rate_name(d->rate), (d->flags & SLSDEM_MODULE_MAY_RETRY) ? " may-retry" : "",
         (d->flags & SLSDEM_MODULE_START_DORMANT) ? " starts-dormant" : "",
         (d->flags & SLSDEM_MODULE_ADAPTIVE_SUBSTEPS) ? " adaptive-substeps" : "");
  printf("phases:");
  static const char *const phases[] = {"motion",      "heat_sources", "heat_fluxes",
                                       "temperature", "sintering",    "diagnostics"};
  int any = 0;
  for (int p = 0; p < SLSDEM_PHASE_COUNT; p++)
    if (d->phase[p]) {
      printf(" %s", phases[p]);
      any = 1;
    }
  printf("%s\nevents:", any ? "" : " (none)");
  for (size_t k = 0; k < d->n_events; k++)
    printf(" %s", d->events[k]);
  printf("%s\n", d->n_events ? "" : " (none)");
  if (d->references)
    printf("references: %s\n", d->references);
  print_params("parameters", d->params, d->n_params);
  print_params("material properties", d->material_props, d->n_material_props);
  print_fields("fields", d->fields, d->n_fields);
  print_fields("pair fields", d->pair_fields, d->n_pair_fields);
  return EXIT_OK;
}
