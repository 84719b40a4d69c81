/* Crash-safe file replacement (temp + fsync + rename + directory fsync). */
#include "atomic_file.h"

#include <slsdem/errors.h>

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

char *sd_path_concat(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  char *s = malloc(la + lb + 1);
  if (!s)
    return NULL;
  memcpy(s, a, la);
  memcpy(s + la, b, lb + 1);
  return s;
}

int sd_fsync_path(const char *path, char *why, size_t why_len) {
  int fd = open(path, O_RDONLY);
  if (fd < 0) {
    snprintf(why, why_len, "%s: cannot open for fsync: %s", path, strerror(errno));
    return SLSDEM_ERR_IO;
  }
  int rc = 0;
  if (fsync(fd) != 0) {
    snprintf(why, why_len, "%s: fsync failed: %s", path, strerror(errno));
    rc = SLSDEM_ERR_IO;
  }
  close(fd);
  return rc;
}

int sd_fsync_parent_dir(const char *path, char *why, size_t why_len) {
  const char *slash = strrchr(path, '/');
  char *dir;
  if (!slash)
    dir = strdup(".");
  else if (slash == path)
    dir = strdup("/");
  else {
    dir = malloc((size_t)(slash - path) + 1);
    if (dir) {
      memcpy(dir, path, (size_t)(slash - path));
      dir[slash - path] = '\0';
    }
  }
  if (!dir) {
    snprintf(why, why_len, "%s: out of memory", path);
    return SLSDEM_ERR_NOMEM;
  }
  int rc = 0;
  int fd = open(dir, O_RDONLY);
  if (fd < 0) {
    snprintf(why, why_len, "%s: cannot open directory for fsync: %s", dir, strerror(errno));
    rc = SLSDEM_ERR_IO;
  } else {
    /* Some file systems refuse fsync on directories (EINVAL): nothing to make durable. */
    if (fsync(fd) != 0 && errno != EINVAL) {
      snprintf(why, why_len, "%s: directory fsync failed: %s", dir, strerror(errno));
      rc = SLSDEM_ERR_IO;
    }
    close(fd);
  }
  free(dir);
  return rc;
}

int sd_atomic_commit(const char *tmp, const char *path, char *why, size_t why_len) {
  int rc = sd_fsync_path(tmp, why, why_len);
  if (rc)
    return rc;
  if (rename(tmp, path) != 0) {
    snprintf(why, why_len, "%s: cannot rename %s over it: %s", path, tmp, strerror(errno));
    return SLSDEM_ERR_IO;
  }
  return sd_fsync_parent_dir(path, why, why_len);
}

/* durable: fsync the file before the rename and the directory after it. */
static int write_then_rename(const char *path, const void *data, size_t len, int durable, char *why,
                             size_t why_len) {
  char *tmp = sd_path_concat(path, ".tmp");
  if (!tmp) {
    snprintf(why, why_len, "%s: out of memory", path);
    return SLSDEM_ERR_NOMEM;
  }
  int rc = 0;
  int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (fd < 0) {
    snprintf(why, why_len, "%s: cannot create: %s", tmp, strerror(errno));
    free(tmp);
    return SLSDEM_ERR_IO;
  }
  const char *p = data;
  size_t left = len;
  while (left > 0) {
    ssize_t w = write(fd, p, left);
    if (w < 0) {
      if (errno == EINTR)
        continue;
      snprintf(why, why_len, "%s: write failed: %s", tmp, strerror(errno));
      rc = SLSDEM_ERR_IO;
      break;
    }
    p += w;
    left -= (size_t)w;
  }
  if (!rc && durable && fsync(fd) != 0) {
    snprintf(why, why_len, "%s: fsync failed: %s", tmp, strerror(errno));
    rc = SLSDEM_ERR_IO;
  }
  if (close(fd) != 0 && !rc) {
    snprintf(why, why_len, "%s: close failed: %s", tmp, strerror(errno));
    rc = SLSDEM_ERR_IO;
  }
  if (!rc && rename(tmp, path) != 0) {
    snprintf(why, why_len, "%s: cannot rename %s over it: %s", path, tmp, strerror(errno));
    rc = SLSDEM_ERR_IO;
  }
  if (rc)
    unlink(tmp);
  else if (durable)
    rc = sd_fsync_parent_dir(path, why, why_len);
  free(tmp);
  return rc;
}

int sd_atomic_write(const char *path, const void *data, size_t len, char *why, size_t why_len) {
  return write_then_rename(path, data, len, 1, why, why_len);
}

int sd_atomic_replace(const char *path, const void *data, size_t len, char *why, size_t why_len) {
  return write_then_rename(path, data, len, 0, why, why_len);
}
