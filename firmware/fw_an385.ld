/* firmware/fw_an385.ld: MPS2 AN385 (docs/firmware.md): code and constants in the 4 MiB at 0, data, bss
 * and the stack in the 16 MiB PSRAM at 0x21000000. qemu's -kernel loads each ELF segment at its
 * address, so .data needs no copy from flash. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x21000000, LENGTH = 16M
}
INCLUDE fw_sections.ld
