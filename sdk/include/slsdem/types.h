/* slsdem SDK — basic types, ABI version and the frozen descriptor header.
 *
 * Versioning policy (docs/abi.md): ABI major changes on any incompatible
 * change; ABI minor grows when members are appended to the descriptor or the
 * host table. The core loads a module of the same major whose minor is not
 * newer than its own. The header below never moves or changes between
 * versions, so any core can read any module's header to refuse it politely.
 */
#ifndef SLSDEM_TYPES_H
#define SLSDEM_TYPES_H

#include <stddef.h>
#include <stdint.h>

#define SLSDEM_ABI_MAGIC 0x534c5344u /* "SLSD" */
#define SLSDEM_ABI_MAJOR 1
#define SLSDEM_ABI_MINOR 4

/* Name of the one symbol every module exports (see SLSDEM_MODULE_DEFINE). */
#define SLSDEM_ENTRY_SYMBOL "slsdem_module_entry"

typedef double slsdem_real;   /* floating type of every real field */
typedef int64_t slsdem_index; /* local row index: valid for one hook only */
typedef int64_t slsdem_gid;   /* global particle id: stable for the run */

/* Frozen: first member of every descriptor, layout fixed forever. */
typedef struct slsdem_abi_header {
  uint32_t magic;           /* SLSDEM_ABI_MAGIC */
  uint32_t descriptor_size; /* sizeof(slsdem_module_descriptor) seen by the module */
  uint16_t abi_major;
  uint16_t abi_minor;
  uint8_t real_size;    /* sizeof(slsdem_real) */
  uint8_t index_size;   /* sizeof(slsdem_index) */
  uint8_t pointer_size; /* sizeof(void *) */
  uint8_t reserved;     /* zero */
} slsdem_abi_header;

#define SLSDEM_ABI_HEADER_INIT(descriptor_type)                                                    \
  {                                                                                                \
    SLSDEM_ABI_MAGIC, (uint32_t)sizeof(descriptor_type), SLSDEM_ABI_MAJOR, SLSDEM_ABI_MINOR,       \
        (uint8_t)sizeof(slsdem_real), (uint8_t)sizeof(slsdem_index), (uint8_t)sizeof(void *), 0    \
  }

/* Number of elements of a static array, for descriptor tables. */
#define SLSDEM_COUNT(array) (sizeof(array) / sizeof((array)[0]))

#endif
