/* The twin file driver: an HDF5 virtual file driver that makes every flush
 * of a file being written atomic for readers of its name, so that a writer
 * killed at any moment (SIGKILL included, even in the middle of a flush)
 * leaves at that name the file as it was at its last completed flush.
 *
 * Why: HDF5 (1.10, without SWMR) rewrites metadata in place when it flushes:
 * adding a group to /frames rewrites that group's local heap and B-tree.
 * A writer killed halfway through those writes leaves a file HDF5 cannot
 * read ("bad heap free list"), with every frame flushed before lost.
 *
 * How: the library's writes go to a working twin, NAME.twin. A flush ends
 * by exchanging the names of the working twin and NAME in one
 * renameat2(RENAME_EXCHANGE) call, so NAME names a complete file at every
 * instant. The other twin, which holds the state of the previous flush,
 * then becomes the working twin: the byte ranges written since that flush
 * are copied into it from the file just committed, so it is that file
 * again. Each byte is written twice; the directory holds two full copies of
 * the file while it is open. Readers open NAME with any HDF5 driver: the
 * file format is HDF5's own, and the driver adds nothing to it.
 *
 * Where names cannot be exchanged, the twins are NAME.twin0 and NAME.twin1
 * and a flush ends by hard-linking the working one to NAME.next and renaming
 * that over NAME (as safe; slower on ext4, whose rename over a file starts
 * its writeback). Where hard links are refused too, NAME is written in
 * place, as HDF5's sec2 driver does, and a kill during a flush can damage it.
 *
 * Guarantees are against the death of the process, not of the machine: no
 * flush calls fsync (the caller does, when it closes the file). A flush that
 * fails once it has renamed (bringing the other twin up to date) leaves NAME
 * at that flush and refuses every later write: the file stays as it was.
 *
 * Limits: create only (H5F_ACC_TRUNC); one writer; a reader that keeps NAME
 * open across two flushes sees the file change under it. After a crash the
 * twin(s) and NAME.next stay beside NAME; the next create at NAME removes them.
 *
 * Ownership: the driver owns its twins; closing the HDF5 file removes them
 * and leaves NAME, the last committed state.
 */
#ifndef SD_TWIN_FILE_DRIVER_H
#define SD_TWIN_FILE_DRIVER_H

#include <hdf5.h>

/* How the driver commits a flush. */
typedef enum sd_twin_mode {
  SD_TWIN_IN_PLACE = 0, /* one file written in place (not crash-safe during a flush) */
  SD_TWIN_EXCHANGE = 1, /* renameat2(RENAME_EXCHANGE) swaps NAME and NAME.twin */
  SD_TWIN_LINK = 2      /* NAME.twin0/1, linked to NAME.next and renamed over NAME */
} sd_twin_mode;

/* Sets fapl's driver to the twin file driver in the given mode. Other
 * settings of fapl (the metadata cache) are kept. 0, or -1 with the HDF5
 * error stack set. */
int sd_twin_set_driver(hid_t fapl, sd_twin_mode mode);

/* The best mode the directory of path allows: exchange, else link, else in
 * place (with the reason in why). Probes with two files NAME.probe0/1 and
 * leaves none. A directory where no file can be created gets exchange: the
 * creation of the file itself then fails with its own error. */
sd_twin_mode sd_twin_choose_mode(const char *path, char *why, size_t why_len);

/* Whether the last close of a twin file failed to commit its last writes
 * (or to truncate or close a twin): 1 with the reason in why (len bytes), or
 * 0; clears the reason. Such a close reports success to HDF5, which keeps a
 * file whose driver failed to close half torn down and crashes when it
 * closes it again as the library shuts down. NAME is then the file as at
 * its last successful flush. Callers flush before they close, so that a
 * failure to write is reported by the flush. */
int sd_twin_close_failure(char *why, size_t len);

/* Test hook. Counts file events of the driver (write, truncate, exchange,
 * link, rename, and each copy into the other twin) in this process. Arming
 * with n >= 0 makes event number n from now on go wrong as how says. n < 0
 * disarms. Returns the number of events since the previous call. */
enum {
  SD_TWIN_FAULT_KILL = 0, /* SIGKILL before the event */
  SD_TWIN_FAULT_TEAR = 1, /* a write: half of it reaches the file, then SIGKILL (else KILL) */
  SD_TWIN_FAULT_FAIL = 2  /* the event fails with EIO, as a full or broken disk would */
};
long sd_twin_fault_arm(long n, int how);

/* Test hook: mode >= 0 makes sd_twin_set_driver use that mode whatever it is
 * asked (to compare the modes, and to show what the twins prevent); -1
 * restores the choice to the caller. */
void sd_twin_force_mode(int mode);

#endif
