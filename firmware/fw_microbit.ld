/* firmware/fw_microbit.ld: qemu's micro:bit (nRF51, Cortex-M0) with its flash and SRAM enlarged
 * through the SoC's properties (-global nrf51-soc.flash-size=..., sram-size=...; the real part has
 * 256 KiB and 16 KiB: docs/firmware.md): flash at 0, SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 1M
}
INCLUDE fw_sections.ld
