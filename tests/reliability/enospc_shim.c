/* A disk that fills at a chosen byte (LD_PRELOAD; tests/reliability/write_failure.py --mode
 * budget). Writes (write, pwrite, pwrite64, writev) to files whose path starts with
 * THINSHELL_SHIM_DIR count against THINSHELL_SHIM_BUDGET bytes; the write that reaches the budget
 * is cut short there and every later one fails with ENOSPC. Other files are untouched. With
 * THINSHELL_SHIM_REPORT set, the bytes written there are printed to stderr at exit, as
 * "enospc_shim: written N". Where a real disk fills depends on a race with whatever else writes
 * to it; this one fills at the same byte every run, so a test can try every part of a write.
 * Only calls from outside libc pass through here (HDF5's writes do; libc's stdio, under the
 * text files' std::ofstream, calls its own write directly: those files are not counted). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long long budget = -1, written = 0;
static const char *dir = NULL;

static void init(void) {
  if (budget >= 0) return;
  const char *b = getenv("THINSHELL_SHIM_BUDGET");
  budget = b ? atoll(b) : (1LL << 62);
  dir = getenv("THINSHELL_SHIM_DIR");
}

static int counted(int fd) {
  if (!dir) return 0;
  char link[64], target[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n < 0) return 0;
  target[n] = '\0';
  return strncmp(target, dir, strlen(dir)) == 0;
}

/* How much of an n-byte write to fd goes through (-1: none, errno ENOSPC). */
static ssize_t admit(int fd, size_t n) {
  init();
  if (!counted(fd)) return (ssize_t)n;
  if (written >= budget) {
    errno = ENOSPC;
    return -1;
  }
  if ((long long)n > budget - written) n = (size_t)(budget - written);
  written += (long long)n;
  return (ssize_t)n;
}

typedef ssize_t (*write_fn)(int, const void *, size_t);
typedef ssize_t (*pwrite_fn)(int, const void *, size_t, off_t);
typedef ssize_t (*writev_fn)(int, const struct iovec *, int);

/* The function of that name after this library (libc's). */
#define NEXT(name, type)                                                                         \
  static type next_##name = NULL;                                                                \
  if (!next_##name) next_##name = (type)dlsym(RTLD_NEXT, #name)

ssize_t write(int fd, const void *buf, size_t n) {
  NEXT(write, write_fn);
  const ssize_t k = admit(fd, n);
  return k < 0 ? -1 : next_write(fd, buf, (size_t)k);
}

ssize_t pwrite(int fd, const void *buf, size_t n, off_t off) {
  NEXT(pwrite, pwrite_fn);
  const ssize_t k = admit(fd, n);
  return k < 0 ? -1 : next_pwrite(fd, buf, (size_t)k, off);
}

ssize_t pwrite64(int fd, const void *buf, size_t n, off_t off) {
  NEXT(pwrite64, pwrite_fn);
  const ssize_t k = admit(fd, n);
  return k < 0 ? -1 : next_pwrite64(fd, buf, (size_t)k, off);
}

ssize_t writev(int fd, const struct iovec *iov, int count) {
  NEXT(writev, writev_fn);
  NEXT(write, write_fn);
  init();
  if (!counted(fd)) return next_writev(fd, iov, count);
  ssize_t total = 0; /* piece by piece: a short write stops at the budget */
  for (int i = 0; i < count; ++i) {
    const ssize_t k = admit(fd, iov[i].iov_len);
    if (k < 0) return total > 0 ? total : -1;
    const ssize_t w = next_write(fd, iov[i].iov_base, (size_t)k);
    if (w < 0) return total > 0 ? total : -1;
    total += w;
    if ((size_t)w < iov[i].iov_len) break;
  }
  return total;
}

__attribute__((destructor)) static void report(void) {
  if (getenv("THINSHELL_SHIM_REPORT")) fprintf(stderr, "enospc_shim: written %lld\n", written);
}
