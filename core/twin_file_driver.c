/* The twin file driver (see twin_file_driver.h for what it guarantees). */
#define _GNU_SOURCE
#include "twin_file_driver.h"

#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The largest address an off_t reaches, as HDF5's sec2 driver has it. */
#define TWIN_MAXADDR (((haddr_t)1 << (8 * sizeof(off_t) - 1)) - 1)

typedef struct twin_info {
  sd_twin_mode mode;
} twin_info;

/* A byte range written since the last commit. */
typedef struct twin_range {
  haddr_t addr, end;
} twin_range;

typedef struct twin_file {
  H5FD_t pub; /* first: the library sees this */
  sd_twin_mode mode;
  int fd[2];          /* the twins, or fd[0] = the file itself in place */
  char *name;         /* the committed name readers open */
  char *twin_name[2]; /* exchange: NAME.twin is the working twin, whichever it is;
                         link: NAME.twin0, NAME.twin1 */
  char *next_name;    /* link: NAME.next, the link renamed over NAME */
  int cur;            /* index of the working twin */
  haddr_t eoa, eof;   /* end of allocation (the library's), end of the working twin */
  dev_t dev;          /* identity of the file for cmp */
  ino_t ino;
  int dirty;          /* something was written or truncated since the last commit */
  int kernel_copy;    /* copy_file_range works between the twins */
  int broken;         /* a commit failed after publishing: no more writes (NAME is safe) */
  twin_range *ranges; /* written since the last commit, in order */
  size_t n_ranges, cap_ranges;
} twin_file;

static hid_t twin_driver_id = H5I_INVALID_HID;

/* ---- fault injection (tests) ---------------------------------------------- */

static long fault_events, fault_at = -1;
static int fault_how;

long sd_twin_fault_arm(long n, int how) {
  long seen = fault_events;
  fault_events = 0;
  fault_at = n;
  fault_how = how;
  return seen;
}

enum { FAULT_NONE = 0, FAULT_TEAR = 1, FAULT_FAIL = 2 };

/* Counts one event. When it is the armed one: kills the process (before the
 * event), or returns FAULT_TEAR for a write to tear (the caller writes half,
 * then calls fault_die), or FAULT_FAIL with errno = EIO for the caller to
 * fail the event as the system would. */
static int fault_event(int tearable) {
  long k = fault_events++;
  if (fault_at < 0 || k != fault_at)
    return FAULT_NONE;
  if (fault_how == SD_TWIN_FAULT_FAIL) {
    errno = EIO;
    return FAULT_FAIL;
  }
  if (tearable && fault_how == SD_TWIN_FAULT_TEAR)
    return FAULT_TEAR;
  raise(SIGKILL);
  return FAULT_NONE;
}

static void fault_die(void) { raise(SIGKILL); }

static int force_mode = -1;
void sd_twin_force_mode(int mode) { force_mode = mode; }

/* ---- errors ----------------------------------------------------------------- */

/* While a file closes, errors are kept here instead of pushed: the close
 * then reports success, because HDF5 1.10 keeps a file whose driver failed
 * to close (or to truncate at its close) half torn down, and crashes in
 * H5F__close_cb when it closes it again as the library shuts down at exit.
 * The caller reads the reason with sd_twin_close_failure. */
static int closing_quietly;
static char close_failure[1200];

/* Pushes msg onto HDF5's error stack (minor: H5E_CANTOPENFILE,
 * H5E_WRITEERROR, ...), or keeps the first of a close. */
static void push_error(hid_t minor, const char *msg) {
  if (closing_quietly) {
    if (!close_failure[0])
      snprintf(close_failure, sizeof close_failure, "%s", msg);
    return;
  }
  H5Epush2(H5E_DEFAULT, __FILE__, "twin file driver", __LINE__, H5E_ERR_CLS, H5E_VFL, minor, "%s",
           msg);
}

int sd_twin_close_failure(char *why, size_t len) {
  int failed = close_failure[0] != '\0';
  if (why && len)
    snprintf(why, len, "%s", close_failure);
  close_failure[0] = '\0';
  return failed;
}

/* What failed on path, with errno's reason. */
static void push_errno(hid_t minor, const char *what, const char *path) {
  char msg[1200];
  snprintf(msg, sizeof msg, "%s %s: %s", what, path, strerror(errno));
  push_error(minor, msg);
}

/* ---- plain I/O ---------------------------------------------------------------- */

static int write_all(int fd, const void *buf, size_t size, off_t at) {
  const unsigned char *p = buf;
  while (size > 0) {
    ssize_t n = pwrite(fd, p, size, at);
    if (n < 0 && errno == EINTR)
      continue;
    if (n <= 0)
      return -1;
    p += n;
    size -= (size_t)n;
    at += n;
  }
  return 0;
}

/* Reads size bytes at at; bytes past the end of the file read as zeros. */
static int read_all(int fd, void *buf, size_t size, off_t at) {
  unsigned char *p = buf;
  while (size > 0) {
    ssize_t n = pread(fd, p, size, at);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0)
      return -1;
    if (n == 0) {
      memset(p, 0, size);
      return 0;
    }
    p += n;
    size -= (size_t)n;
    at += n;
  }
  return 0;
}

/* ---- the commit ------------------------------------------------------------------ */

static int note_range(twin_file *f, haddr_t addr, haddr_t end) {
  if (f->n_ranges > 0) {
    twin_range *last = &f->ranges[f->n_ranges - 1];
    if (addr <= last->end && end >= last->addr) { /* touches the last one: widen it */
      last->addr = addr < last->addr ? addr : last->addr;
      last->end = end > last->end ? end : last->end;
      return 0;
    }
  }
  if (f->n_ranges == f->cap_ranges) {
    size_t cap = f->cap_ranges ? 2 * f->cap_ranges : 64;
    twin_range *r = realloc(f->ranges, cap * sizeof *r);
    if (!r)
      return -1;
    f->ranges = r;
    f->cap_ranges = cap;
  }
  f->ranges[f->n_ranges++] = (twin_range){addr, end};
  return 0;
}

#define TWIN_COPY_BLOCK ((size_t)1 << 22)

/* Copies n bytes at at from twin from to twin to: in the kernel where it can
 * (no copy through user space), else through a buffer. */
static int copy_range(twin_file *f, int from, int to, off_t at, size_t n) {
  while (n > 0 && f->kernel_copy) {
    off_t in = at, out = at;
    ssize_t got = copy_file_range(f->fd[from], &in, f->fd[to], &out, n, 0);
    if (got < 0 && errno == EINTR)
      continue;
    if (got <= 0) {
      if (got < 0 && errno != EXDEV && errno != ENOSYS && errno != EINVAL && errno != EOPNOTSUPP)
        return -1;
      f->kernel_copy = 0; /* not here: copy through the buffer from now on */
      break;
    }
    at += got;
    n -= (size_t)got;
  }
  unsigned char buf[1 << 16];
  while (n > 0) {
    size_t m = n < sizeof buf ? n : sizeof buf;
    if (read_all(f->fd[from], buf, m, at) != 0 || write_all(f->fd[to], buf, m, at) != 0)
      return -1;
    at += (off_t)m;
    n -= m;
  }
  return 0;
}

/* Makes the working twin the file at NAME, then brings the other twin to the
 * same bytes and makes it the working twin. A death at any point leaves NAME
 * naming either the previous commit or this one, each complete. */
static int commit(twin_file *f) {
  if (!f->dirty)
    return 0;
  if (f->mode == SD_TWIN_IN_PLACE) {
    f->dirty = 0;
    return 0;
  }
  if (f->broken)
    return -1;
  int from = f->cur, to = 1 - f->cur;
  /* A failure before NAME changes leaves all as it was (a later flush tries
   * again); after it, the twin that would take the next writes is the one at
   * NAME, so the driver is broken and takes none. */
  int fault = fault_event(0);
  if (f->mode == SD_TWIN_EXCHANGE) {
    /* One call swaps the names: NAME gets this commit, NAME.twin the previous one. */
    if (fault == FAULT_FAIL ||
        renameat2(AT_FDCWD, f->twin_name[0], AT_FDCWD, f->name, RENAME_EXCHANGE) != 0) {
      push_errno(H5E_WRITEERROR, "cannot exchange with", f->name);
      return -1;
    }
  } else {
    if (fault == FAULT_FAIL || link(f->twin_name[from], f->next_name) != 0) {
      if (fault == FAULT_FAIL || errno != EEXIST || unlink(f->next_name) != 0 ||
          link(f->twin_name[from], f->next_name) != 0) {
        push_errno(H5E_WRITEERROR, "cannot link", f->next_name);
        return -1;
      }
    }
    if (fault_event(0) == FAULT_FAIL || rename(f->next_name, f->name) != 0) {
      push_errno(H5E_WRITEERROR, "cannot rename over", f->name);
      return -1;
    }
  }
  /* NAME is now this commit. The other twin holds the previous one: copy in
   * what was written since. Source ranges past the end were truncated away. */
  for (size_t k = 0; k < f->n_ranges; k++) {
    haddr_t a = f->ranges[k].addr, e = f->ranges[k].end < f->eof ? f->ranges[k].end : f->eof;
    while (a < e) {
      size_t n = e - a < TWIN_COPY_BLOCK ? (size_t)(e - a) : TWIN_COPY_BLOCK;
      int torn = fault_event(1);
      if (torn == FAULT_FAIL || copy_range(f, from, to, (off_t)a, torn ? n / 2 : n) != 0) {
        push_errno(H5E_WRITEERROR, "cannot copy the last flush into the other twin of", f->name);
        f->broken = 1;
        return -1;
      }
      if (torn)
        fault_die();
      a += n;
    }
  }
  if (fault_event(0) == FAULT_FAIL || ftruncate(f->fd[to], (off_t)f->eof) != 0) {
    push_errno(H5E_TRUNCATED, "cannot set the length of the other twin of", f->name);
    f->broken = 1;
    return -1;
  }
  f->cur = to;
  f->n_ranges = 0;
  f->dirty = 0;
  return 0;
}

/* ---- driver callbacks -------------------------------------------------------------- */

static H5FD_t *twin_open(const char *name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
  if (!name || !*name || maxaddr == 0 || maxaddr == HADDR_UNDEF || maxaddr > TWIN_MAXADDR)
    return NULL;
  if (!(flags & H5F_ACC_TRUNC) || !(flags & H5F_ACC_RDWR)) {
    push_error(H5E_CANTOPENFILE, "the twin file driver only creates files (H5F_ACC_TRUNC)");
    return NULL;
  }
  const twin_info *info = H5Pget_driver_info(fapl);
  twin_file *f = calloc(1, sizeof *f);
  if (!f)
    return NULL;
  f->mode = info ? info->mode : SD_TWIN_IN_PLACE;
  f->kernel_copy = 1;
  f->fd[0] = f->fd[1] = -1;
  f->name = strdup(name);
  char *stale[4] = {sd_path_concat(name, ".twin"), sd_path_concat(name, ".twin0"),
                    sd_path_concat(name, ".twin1"), sd_path_concat(name, ".next")};
  int ok = f->name && stale[0] && stale[1] && stale[2] && stale[3];
  /* Leftovers of a writer that died: a stale twin may still be linked to a
   * stale NAME, so each is unlinked before anything is created. */
  for (int k = 0; k < 4 && ok; k++)
    unlink(stale[k]);
  if (f->mode == SD_TWIN_EXCHANGE) {
    f->twin_name[0] = stale[0];
    stale[0] = NULL;
  } else if (f->mode == SD_TWIN_LINK) {
    f->twin_name[0] = stale[1];
    f->twin_name[1] = stale[2];
    f->next_name = stale[3];
    stale[1] = stale[2] = stale[3] = NULL;
  }
  for (int k = 0; k < 4; k++)
    free(stale[k]);
  if (!ok)
    goto fail;
  unlink(name);
  /* exchange: fd[0] is NAME.twin and fd[1] is NAME (empty until the first
   * commit); link: the two twins; in place: NAME alone. */
  const char *paths[2] = {f->mode == SD_TWIN_IN_PLACE ? name : f->twin_name[0],
                          f->mode == SD_TWIN_EXCHANGE ? name : f->twin_name[1]};
  for (int k = 0; k < (f->mode == SD_TWIN_IN_PLACE ? 1 : 2); k++) {
    f->fd[k] = open(paths[k], O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (f->fd[k] < 0) {
      push_errno(H5E_CANTOPENFILE, "cannot create", paths[k]);
      goto fail;
    }
  }
  struct stat st;
  if (fstat(f->fd[0], &st) != 0) {
    push_errno(H5E_CANTOPENFILE, "cannot stat", name);
    goto fail;
  }
  f->dev = st.st_dev;
  f->ino = st.st_ino;
  return &f->pub;
fail:
  for (int k = 0; k < 2; k++)
    if (f->fd[k] >= 0)
      close(f->fd[k]);
  unlink(name);
  for (int k = 0; k < 2; k++)
    if (f->twin_name[k])
      unlink(f->twin_name[k]);
  free(f->name);
  free(f->twin_name[0]);
  free(f->twin_name[1]);
  free(f->next_name);
  free(f);
  return NULL;
}

/* Always succeeds (see closing_quietly); a failure to commit or to close a
 * twin is kept for sd_twin_close_failure. */
static herr_t twin_close(H5FD_t *file) {
  twin_file *f = (twin_file *)file;
  closing_quietly = 1;
  if (!f->broken) /* broken: NAME is the last flush */
    (void)commit(f);
  for (int k = 0; k < 2; k++) {
    if (f->fd[k] >= 0 && close(f->fd[k]) != 0)
      push_errno(H5E_CLOSEERROR, "cannot close a twin of", f->name);
    if (f->twin_name[k])
      unlink(f->twin_name[k]); /* NAME keeps the committed twin */
  }
  free(f->ranges);
  free(f->name);
  free(f->twin_name[0]);
  free(f->twin_name[1]);
  free(f->next_name);
  free(f);
  closing_quietly = 0;
  return 0;
}

static int twin_cmp(const H5FD_t *a, const H5FD_t *b) {
  const twin_file *f = (const twin_file *)a, *g = (const twin_file *)b;
  if (f->dev != g->dev)
    return f->dev < g->dev ? -1 : 1;
  if (f->ino != g->ino)
    return f->ino < g->ino ? -1 : 1;
  return 0;
}

static herr_t twin_query(const H5FD_t *file, unsigned long *flags) {
  (void)file;
  *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
           H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
  return 0;
}

static haddr_t twin_get_eoa(const H5FD_t *file, H5FD_mem_t type) {
  (void)type;
  return ((const twin_file *)file)->eoa;
}

static herr_t twin_set_eoa(H5FD_t *file, H5FD_mem_t type, haddr_t addr) {
  (void)type;
  ((twin_file *)file)->eoa = addr;
  return 0;
}

static haddr_t twin_get_eof(const H5FD_t *file, H5FD_mem_t type) {
  (void)type;
  return ((const twin_file *)file)->eof;
}

static herr_t twin_get_handle(H5FD_t *file, hid_t fapl, void **handle) {
  (void)fapl;
  twin_file *f = (twin_file *)file;
  *handle = &f->fd[f->cur];
  return 0;
}

static herr_t twin_read(H5FD_t *file, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                        void *buf) {
  (void)type;
  (void)dxpl;
  twin_file *f = (twin_file *)file;
  if (addr == HADDR_UNDEF || addr + size > f->eoa)
    return -1;
  return read_all(f->fd[f->cur], buf, size, (off_t)addr) == 0 ? 0 : -1;
}

static herr_t twin_write(H5FD_t *file, H5FD_mem_t type, hid_t dxpl, haddr_t addr, size_t size,
                         const void *buf) {
  (void)type;
  (void)dxpl;
  twin_file *f = (twin_file *)file;
  if (addr == HADDR_UNDEF || addr + size > f->eoa)
    return -1;
  if (f->broken) {
    char msg[1100];
    snprintf(msg, sizeof msg, "%s: an earlier flush failed; the file keeps its last flush",
             f->name);
    push_error(H5E_WRITEERROR, msg);
    return -1;
  }
  int torn = fault_event(1);
  if (f->mode != SD_TWIN_IN_PLACE && note_range(f, addr, addr + size) != 0)
    return -1;
  if (torn == FAULT_FAIL ||
      write_all(f->fd[f->cur], buf, torn ? size / 2 : size, (off_t)addr) != 0) {
    push_errno(H5E_WRITEERROR, "cannot write", f->name);
    return -1;
  }
  if (torn)
    fault_die();
  f->dirty = 1;
  if (addr + size > f->eof)
    f->eof = addr + size;
  return 0;
}

static herr_t twin_flush(H5FD_t *file, hid_t dxpl, hbool_t closing) {
  (void)dxpl;
  if (!closing)
    return commit((twin_file *)file) == 0 ? 0 : -1;
  /* the flush of a close: twin_close commits (again) and keeps a failure */
  return 0;
}

/* Sets the working file's length to the allocation, as sec2 does at a flush:
 * HDF5 refuses a file shorter than its superblock's end of allocation. */
static herr_t twin_truncate(H5FD_t *file, hid_t dxpl, hbool_t closing) {
  (void)dxpl;
  twin_file *f = (twin_file *)file;
  if (f->eoa == f->eof || f->broken)
    return f->broken && !closing ? -1 : 0;
  if (fault_event(0) == FAULT_FAIL || ftruncate(f->fd[f->cur], (off_t)f->eoa) != 0) {
    /* at the close: kept for sd_twin_close_failure, as twin_close's own */
    const int quiet = closing_quietly;
    closing_quietly = quiet || closing;
    push_errno(H5E_TRUNCATED, "cannot set the length of", f->name);
    closing_quietly = quiet;
    return closing ? 0 : -1;
  }
  f->eof = f->eoa;
  f->dirty = 1;
  return 0;
}

static const H5FD_class_t twin_class = {
    .name = "slsdem_twin",
    .maxaddr = TWIN_MAXADDR,
    .fc_degree = H5F_CLOSE_WEAK,
    .fapl_size = sizeof(twin_info),
    .open = twin_open,
    .close = twin_close,
    .cmp = twin_cmp,
    .query = twin_query,
    .get_eoa = twin_get_eoa,
    .set_eoa = twin_set_eoa,
    .get_eof = twin_get_eof,
    .get_handle = twin_get_handle,
    .read = twin_read,
    .write = twin_write,
    .flush = twin_flush,
    .truncate = twin_truncate,
    .fl_map = H5FD_FLMAP_DICHOTOMY,
};

int sd_twin_set_driver(hid_t fapl, sd_twin_mode mode) {
  if (twin_driver_id < 0 || H5Iget_type(twin_driver_id) != H5I_VFL)
    twin_driver_id = H5FDregister(&twin_class);
  if (twin_driver_id < 0)
    return -1;
  twin_info info = {force_mode >= 0 ? (sd_twin_mode)force_mode : mode};
  return H5Pset_driver(fapl, twin_driver_id, &info) < 0 ? -1 : 0;
}

sd_twin_mode sd_twin_choose_mode(const char *path, char *why, size_t why_len) {
  char *a = sd_path_concat(path, ".probe0"), *b = sd_path_concat(path, ".probe1");
  sd_twin_mode mode = SD_TWIN_IN_PLACE;
  if (!a || !b) {
    snprintf(why, why_len, "out of memory");
    goto done;
  }
  unlink(a);
  unlink(b);
  int fa = open(a, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  int fb = fa < 0 ? -1 : open(b, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fa < 0 || fb < 0) /* the directory takes no file: creating the output will say so */
    mode = SD_TWIN_EXCHANGE;
  else if (renameat2(AT_FDCWD, a, AT_FDCWD, b, RENAME_EXCHANGE) == 0)
    mode = SD_TWIN_EXCHANGE;
  else {
    int exchange_errno = errno;
    unlink(b);
    if (link(a, b) == 0)
      mode = SD_TWIN_LINK;
    else
      snprintf(why, why_len,
               "the file system neither exchanges two names (%s) nor hard-links a file (%s)",
               strerror(exchange_errno), strerror(errno));
  }
  if (fa >= 0)
    close(fa);
  if (fb >= 0)
    close(fb);
  unlink(a);
  unlink(b);
done:
  free(a);
  free(b);
  return mode;
}
