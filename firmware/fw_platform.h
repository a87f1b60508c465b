/* firmware/fw_platform.h: what fw_platform.c gives the firmware besides the core's overrides. */
#ifndef FW_PLATFORM_H
#define FW_PLATFORM_H

#include <stddef.h>

void fw_puts(const char *s);                    /* the host's console */
int fw_create(const char *path);                /* a file for writing, relative to qemu's directory: handle or -1 */
int fw_write(int fd, const void *p, size_t n);  /* 0 or -1 */
int fw_close(int fd);
void fw_exit(int status);
size_t fw_arena_used(void);
size_t fw_stack_used(void);

#endif
