/* The mps2 boards (AN386 Cortex-M4F, AN500 Cortex-M7) have 4 MiB of code RAM at 0 and 4 MiB of data RAM
   at 0x2000_0000; the sizes below are those of a typical MCU, so that an image too large for a real part
   fails to link here too. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
