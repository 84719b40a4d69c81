/* The local row of a particle given by its global id (linear search: the
 * diagnostics that follow a few grains by id across neighbour rebuilds and
 * compactions). */
#ifndef SD_DIAG_ROWS_H
#define SD_DIAG_ROWS_H

#include <slsdem/types.h>
#include <stdint.h>

/* Row of the particle with id `want` among the n ids, or -1 if absent. */
static inline slsdem_index sd_diag_row_of_id(const int64_t *id, slsdem_index n, int64_t want) {
  for (slsdem_index i = 0; i < n; i++)
    if (id[i] == want)
      return i;
  return -1;
}

#endif
