/* firmware/fw.ld: MPS2 AN385 (docs/firmware.md): code and constants in the 4 MiB at 0, data, bss
 * and the stack in the 16 MiB PSRAM at 0x21000000. qemu's -kernel loads each ELF segment at its
 * address, so .data needs no copy from flash. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x21000000, LENGTH = 16M
}
ENTRY(fw_reset)
SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH
  .text : { *(.text .text.*) *(.glue_7 .glue_7t) } > FLASH
  .rodata : { *(.rodata .rodata.*) } > FLASH
  .ARM.extab : { *(.ARM.extab*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  .data : { *(.data .data.*) } > RAM
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss .bss.* COMMON) . = ALIGN(8); __bss_end__ = .; } > RAM
  end = .;
  __end__ = .;
  .stack (NOLOAD) : { . = ALIGN(8); __stack_bottom = .; . = . + FW_STACK; __stack_top = .; } > RAM
}
