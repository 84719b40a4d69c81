/* ABI gate fixtures: one shared object per refusal case, chosen by ABI_CASE.
 *   1 missing entry symbol        2 bad magic             3 major + 1
 *   4 minor newer than the core   5 minor older (accepted) 6 different real size
 *   7 name not matching the file  8 duplicate name (built twice, two folders)
 *   9 failing create              10 unresolved symbol (linked without --no-undefined)
 */
#include <slsdem/slsdem.h>
#include <stddef.h>

#ifndef ABI_NAME
#error "ABI_NAME must name the module"
#endif

static int failing_create(const slsdem_host *host, void **self) {
  *self = NULL;
  host->report(host->ctx, SLSDEM_ERR_INIT, "fixture refuses to initialise",
               "this module always fails in create", "nothing to fix: it is a test fixture");
  return SLSDEM_ERR_INIT;
}

#if ABI_CASE == 10
void slsdem_fixture_symbol_that_does_not_exist(void);
static int unresolved_setup(void *self, const slsdem_host *host) {
  (void)self;
  (void)host;
  slsdem_fixture_symbol_that_does_not_exist();
  return 0;
}
#endif

static const slsdem_module_descriptor fixture = {
    .header =
        {
#if ABI_CASE == 2
            0xdeadbeefu,
#else
            SLSDEM_ABI_MAGIC,
#endif
#if ABI_CASE == 5
            (uint32_t)offsetof(slsdem_module_descriptor, references),
#else
            (uint32_t)sizeof(slsdem_module_descriptor),
#endif
#if ABI_CASE == 3
            SLSDEM_ABI_MAJOR + 1,
#else
            SLSDEM_ABI_MAJOR,
#endif
#if ABI_CASE == 4
            SLSDEM_ABI_MINOR + 1,
#elif ABI_CASE == 5
            0, /* a 1.0 module: its descriptor ends before `references` */
#else
            SLSDEM_ABI_MINOR,
#endif
#if ABI_CASE == 6
            4,
#else
            (uint8_t)sizeof(slsdem_real),
#endif
            (uint8_t)sizeof(slsdem_index), (uint8_t)sizeof(void *), 0},
#if ABI_CASE == 7
    .name = "abi.some_other_name",
#else
    .name = ABI_NAME,
#endif
    .version = "0.0.1",
    .summary = "ABI gate test fixture",
#if ABI_CASE == 9
    .create = failing_create,
#endif
#if ABI_CASE == 10
    .setup = unresolved_setup,
#endif
};

#if ABI_CASE == 1
SLSDEM_EXPORT const slsdem_module_descriptor *slsdem_not_the_entry(void);
SLSDEM_EXPORT const slsdem_module_descriptor *slsdem_not_the_entry(void) { return &fixture; }
#else
SLSDEM_MODULE_DEFINE(fixture)
#endif
#if ABI_CASE != 9
/* keep the helper referenced so every case compiles warning-free */
void *abi_fixture_unused(void);
SLSDEM_EXPORT void *abi_fixture_unused(void) { return (void *)failing_create; }
#endif
