/* --set path.to.key=value overrides, applied to the YAML tree before validation.
 *
 * Segments are separated by '.'; at a mapping the longest run of segments
 * that is an existing key wins, so module names with dots work
 * ("modules.conduction.contact.integrator"). List items are "[k]" or ".k".
 * A missing key is created (with empty mappings for the segments after it;
 * directly under modules a new key takes two segments, family.variant),
 * and a null value may become a mapping. The value is parsed as YAML, so
 * "[0, 0, -9.81]" and "{x: wall}" work too. Errors are reported at
 * "--set:N:COL": N is the override's number (1-based), COL the position in
 * its text.
 *
 * An override "~path.to.key" (from --unset path.to.key) removes that key
 * of a mapping, a module included: "~modules.dynamics.dem". The key must
 * exist. Overrides apply in order, so a later --set may add it back.
 */
#include "pipeline_internal.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SET_FILE "--set"
#define UNSET_FILE "--unset"

typedef struct ov {
  sd_pload *L;
  const char *text; /* the whole override (after the '~' of an unset) */
  size_t eq;        /* index of '=' (end of the path); an unset: the text's length */
  int line;         /* override number */
  int unset;        /* 1: remove the key instead of setting it */
  sd_ynode *value;  /* parsed before the path is walked, so a bad value changes nothing */
} ov;

static sd_mark at(const ov *o, size_t pos) {
  return (sd_mark){o->unset ? UNSET_FILE : SET_FILE, o->line, (int)pos + 1};
}

static void ov_err(const ov *o, size_t pos, const char *hint, const char *what, const char *path) {
  sd_ld_err(o->L, at(o, pos), NULL, hint, "%s '%.300s': %s%s%s", o->unset ? UNSET_FILE : SET_FILE,
            o->text, what, path && *path ? " at " : "", path && *path ? path : "");
}

/* Removes key k of mapping n. */
static int remove_key(sd_ynode *n, size_t k) {
  sd_ynode_free(n->keys[k]);
  sd_ynode_free(n->values[k]);
  for (size_t t = k + 1; t < n->n; t++) {
    n->keys[t - 1] = n->keys[t];
    n->values[t - 1] = n->values[t];
  }
  n->n--;
  return 0;
}

/* The keys of mapping n as "a, b, c" (for a hint). */
static void key_list(const sd_ynode *n, char *out, size_t cap) {
  size_t used = 0;
  out[0] = '\0';
  for (size_t k = 0; k < n->n && used + 1 < cap; k++) {
    int w = snprintf(out + used, cap - used, "%s%s", k ? ", " : "", n->keys[k]->text);
    if (w < 0)
      break;
    used += (size_t)w;
  }
}

/* Parses the index of a list step starting at *pos; returns -1 on error. */
static long parse_index(const ov *o, size_t *pos) {
  const char *s = o->text;
  size_t p = *pos;
  int bracket = s[p] == '[';
  if (bracket)
    p++;
  size_t start = p;
  while (p < o->eq && isdigit((unsigned char)s[p]))
    p++;
  if (p == start || p - start > 9) {
    ov_err(o, start, "write a list index as [0] or .0", "expected a list index", NULL);
    return -1;
  }
  long k = strtol(s + start, NULL, 10);
  if (bracket) {
    if (p >= o->eq || s[p] != ']') {
      ov_err(o, p, "close the index with ']'", "expected ']'", NULL);
      return -1;
    }
    p++;
  }
  if (p < o->eq && s[p] != '.' && s[p] != '[') {
    ov_err(o, p, "separate keys with '.'", "unexpected character after the index", NULL);
    return -1;
  }
  if (p < o->eq && s[p] == '.')
    p++;
  *pos = p;
  return k;
}

/* Replaces *slot with the parsed value (taking it). */
static int set_value(ov *o, sd_ynode **slot) {
  sd_ynode_free(*slot);
  *slot = o->value;
  o->value = NULL;
  return 0;
}

static int walk(ov *o, sd_ynode **root);

static int apply_one(ov *o, sd_ynode **root) {
  int r = walk(o, root);
  sd_ynode_free(o->value);
  o->value = NULL;
  return r;
}

static int walk(ov *o, sd_ynode **root) {
  const char *s = o->text;
  if (o->unset) {
    const char *eqp = strchr(s, '=');
    if (eqp) {
      ov_err(o, (size_t)(eqp - s), "write --unset path.to.key (no value)",
             "--unset takes a key path, not a value", NULL);
      return -1;
    }
    o->eq = strlen(s);
    if (o->eq == 0) {
      ov_err(o, 0, "write --unset path.to.key", "empty key path", NULL);
      return -1;
    }
    if (!*root) {
      ov_err(o, 0, "the pipeline is empty", "no key to remove", NULL);
      return -1;
    }
  } else {
    const char *eqp = strchr(s, '=');
    if (!eqp) {
      ov_err(o, strlen(s), "write --set path.to.key=value", "missing '='", NULL);
      return -1;
    }
    o->eq = (size_t)(eqp - s);
    if (o->eq == 0) {
      ov_err(o, 0, "write --set path.to.key=value", "empty key path", NULL);
      return -1;
    }
    if (sd_yaml_parse_value(SET_FILE, o->line, (int)o->eq + 1, s + o->eq + 1, s, &o->value,
                            o->L->d))
      return -1;
  }
  if (!*root)
    *root = sd_ynode_map((sd_mark){o->L->base_file, 1, 1});
  if (!*root)
    return -1;
  sd_ynode **slot = root;
  char path[256] = "";
  size_t pos = 0;
  for (;;) {
    sd_ynode *n = *slot;
    if (pos >= o->eq)
      return set_value(o, slot);
    if (o->unset && (sd_ynode_is_null(n) || n->kind == SD_YSCALAR)) {
      char hint[600];
      snprintf(hint, sizeof hint, "'%s' holds no keys; remove it with --unset %s", path, path);
      ov_err(o, pos, hint, "no key to remove", path);
      return -1;
    }
    if (sd_ynode_is_null(n)) { /* an empty value becomes a mapping */
      sd_mark m = n->mark;
      sd_ynode_free(n);
      *slot = n = sd_ynode_map(m);
      if (!n)
        return -1;
    }
    if (n->kind == SD_YSEQ) {
      size_t p0 = pos;
      long k = parse_index(o, &pos);
      if (k < 0)
        return -1;
      if ((size_t)k >= n->n) {
        char what[120];
        snprintf(what, sizeof what, "index %ld is out of range (the list has %zu items)", k, n->n);
        ov_err(o, p0, "use an index of an existing item", what, path);
        return -1;
      }
      sd_kpath kp = sd_kp_idx(path, (size_t)k);
      snprintf(path, sizeof path, "%s", kp.s);
      slot = &n->values[k];
      if (pos >= o->eq) {
        if (o->unset) {
          ov_err(o, p0, "list items cannot be removed; set the whole list with --set",
                 "cannot remove a list item", path);
          return -1;
        }
        return set_value(o, slot);
      }
      continue;
    }
    if (n->kind == SD_YSCALAR) {
      char hint[600];
      snprintf(hint, sizeof hint, "'%s' is a value; set it directly with --set %s=...", path, path);
      ov_err(o, pos, hint, "cannot descend into a value", path);
      return -1;
    }
    /* mapping */
    if (s[pos] == '[') {
      ov_err(o, pos, "use '.key' to select in a mapping", "a list index on a mapping", path);
      return -1;
    }
    size_t limit = pos;
    while (limit < o->eq && s[limit] != '[')
      limit++;
    long found = -1;
    size_t end = limit;
    for (; end > pos; end--) {
      if (end != limit && s[end] != '.')
        continue;
      for (size_t k = 0; k < n->n; k++) {
        const char *key = n->keys[k]->text;
        if (strlen(key) == end - pos && !strncmp(key, s + pos, end - pos)) {
          found = (long)k;
          break;
        }
      }
      if (found >= 0)
        break;
    }
    if (found < 0 && o->unset) {
      char hint[1200], keys[1000];
      key_list(n, keys, sizeof keys);
      snprintf(hint, sizeof hint, "keys here: %s", n->n ? keys : "(none)");
      ov_err(o, pos, hint, "no such key to remove", path);
      return -1;
    }
    if (found < 0) { /* create the next segment */
      end = pos;
      while (end < o->eq && s[end] != '.' && s[end] != '[')
        end++;
      /* a module missing from the file: its name is family.variant */
      if (!strcmp(path, "modules") && end < o->eq && s[end] == '.') {
        end++;
        while (end < o->eq && s[end] != '.' && s[end] != '[')
          end++;
      }
      if (end == pos) {
        ov_err(o, pos, "remove the doubled '.'", "empty key", path);
        return -1;
      }
      if (end < o->eq && s[end] == '[') {
        ov_err(o, end, "only existing lists can be indexed", "cannot create a list", path);
        return -1;
      }
      char name[256];
      snprintf(name, sizeof name, "%.*s", (int)(end - pos), s + pos);
      sd_ynode *key = sd_ynode_scalar(name, at(o, pos));
      sd_ynode *val =
          end < o->eq ? sd_ynode_map(at(o, end + 1)) : sd_ynode_scalar("", at(o, o->eq + 1));
      if (!key || !val || sd_ymap_append(n, key, val)) {
        sd_ynode_free(key);
        sd_ynode_free(val);
        return -1;
      }
      found = (long)n->n - 1;
    }
    if (o->unset && end == o->eq)
      return remove_key(n, (size_t)found);
    sd_kpath kp = sd_kp_key(path, n->keys[found]->text);
    snprintf(path, sizeof path, "%s", kp.s);
    slot = &n->values[found];
    pos = end;
    if (pos < o->eq && s[pos] == '.') {
      pos++;
      if (pos == o->eq) {
        ov_err(o, pos, "remove the trailing '.'", "empty key", path);
        return -1;
      }
    }
  }
}

int sd_apply_overrides(sd_pload *L, sd_ynode **root, const char *const *overrides, size_t n) {
  int bad = 0;
  for (size_t k = 0; k < n; k++) {
    const char *text = overrides[k] ? overrides[k] : "";
    int unset = text[0] == '~';
    ov o = {L, unset ? text + 1 : text, 0, (int)k + 1, unset, NULL};
    if (apply_one(&o, root))
      bad = 1;
  }
  return bad ? -1 : 0;
}
