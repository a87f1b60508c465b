/* firmware/fw_host.c: fw_platform.h on a hosted C library, so that `make test` runs the
 * firmware's own frame code (fw_main.c, built with -DFW_HOST) on the host and compares its dump
 * with lutra render's even where no ARM toolchain is installed (tests/cli/test_firmware_host.sh).
 * The core's lt_malloc is platform/mem.c here; the arena and stack figures are the target's. */
#include <stdio.h>
#include <stdlib.h>

#include "fw_platform.h"

void fw_puts(const char *s) { fputs(s, stdout); }

static FILE *files[4];
int fw_create(const char *path)
{
    for (int i = 0; i < 4; i++)
        if (!files[i]) return (files[i] = fopen(path, "wb")) ? i : -1;
    return -1;
}
int fw_write(int fd, const void *p, size_t n) { return fd >= 0 && fd < 4 && files[fd] && fwrite(p, 1, n, files[fd]) == n ? 0 : -1; }
int fw_close(int fd)
{
    if (fd < 0 || fd >= 4 || !files[fd]) return -1;
    int rc = fclose(files[fd]);
    files[fd] = NULL;
    return rc == 0 ? 0 : -1;
}
void fw_exit(int status) { exit(status); }
size_t fw_arena_used(void) { return 0; }
size_t fw_stack_used(void) { return 0; }
