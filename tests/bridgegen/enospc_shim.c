// LD_PRELOAD shim for the full-disk tests, where a small tmpfs cannot be mounted: write(),
// pwrite() and writev() on files whose path contains $ENOSPC_SHIM_PATH fail with ENOSPC once
// $ENOSPC_SHIM_BYTES bytes (default 65536) have been written to such files.
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

static long long written = 0;

static int full(int fd, size_t count) {
  const char* pattern = getenv("ENOSPC_SHIM_PATH");
  if (pattern == NULL || *pattern == '\0' || fd < 3) return 0;
  char link[64], target[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n <= 0) return 0;
  target[n] = '\0';
  if (strstr(target, pattern) == NULL) return 0;
  const char* limit_text = getenv("ENOSPC_SHIM_BYTES");
  const long long limit = limit_text != NULL ? atoll(limit_text) : 65536;
  if (written + (long long)count > limit) return 1;
  written += (long long)count;
  return 0;
}

ssize_t write(int fd, const void* buf, size_t count) {
  static ssize_t (*real)(int, const void*, size_t) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  if (full(fd, count)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, count);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static ssize_t (*real)(int, const void*, size_t, off_t) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const void*, size_t, off_t))dlsym(RTLD_NEXT, "pwrite");
  if (full(fd, count)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, buf, count, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
  return pwrite(fd, buf, count, offset);
}

ssize_t writev(int fd, const struct iovec* iov, int iovcnt) {
  static ssize_t (*real)(int, const struct iovec*, int) = NULL;
  if (real == NULL) real = (ssize_t(*)(int, const struct iovec*, int))dlsym(RTLD_NEXT, "writev");
  size_t count = 0;
  for (int i = 0; i < iovcnt; ++i) count += iov[i].iov_len;
  if (full(fd, count)) {
    errno = ENOSPC;
    return -1;
  }
  return real(fd, iov, iovcnt);
}
