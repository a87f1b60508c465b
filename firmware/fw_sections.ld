/* firmware/fw_sections.ld: the sections of every board's script (fw_<board>.ld gives MEMORY). */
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
