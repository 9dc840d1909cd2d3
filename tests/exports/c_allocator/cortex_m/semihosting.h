/* Arm semihosting (the "bkpt 0xab" calls qemu-system-arm -semihosting answers): a host file to
 * write the answers to, and the exit with a status. */
#ifndef DODECA_SEMIHOSTING_H
#define DODECA_SEMIHOSTING_H

#include <stdint.h>

static inline int semihosting_call(int op, void* arg) {
  register int r0 __asm("r0") = op;
  register void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

/* SYS_OPEN in mode "wb"; returns the handle or -1. */
static inline int semihosting_open_write(const char* path, int length) {
  uint32_t a[3];
  a[0] = (uint32_t)(uintptr_t)path;
  a[1] = 5; /* "wb" */
  a[2] = (uint32_t)length;
  return semihosting_call(0x01, a);
}

/* SYS_WRITE; returns the number of bytes NOT written. */
static inline int semihosting_write(int handle, const void* data, int length) {
  uint32_t a[3];
  a[0] = (uint32_t)handle;
  a[1] = (uint32_t)(uintptr_t)data;
  a[2] = (uint32_t)length;
  return semihosting_call(0x05, a);
}

static inline int semihosting_close(int handle) {
  uint32_t a[1];
  a[0] = (uint32_t)handle;
  return semihosting_call(0x02, a);
}

/* SYS_EXIT_EXTENDED: ADP_Stopped_ApplicationExit with `status`, which QEMU exits with. */
static inline void semihosting_exit(int status) {
  uint32_t a[2];
  a[0] = 0x20026u;
  a[1] = (uint32_t)status;
  semihosting_call(0x20, a);
  for (;;) {
  }
}

#endif
