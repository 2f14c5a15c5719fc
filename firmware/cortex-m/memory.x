/* The mps2 boards (AN386 Cortex-M4F, AN500 Cortex-M7) have 4 MiB of code RAM at 0 and 4 MiB of data RAM
   at 0x2000_0000; the sizes below are those of a typical MCU (1 MiB flash, 128 KiB RAM: e.g. an STM32F407 or
   STM32F767 class part), so that an image too large for a real part fails to link here too. The test image
   holds the policy's weights (≈ 320 KB for the CPU preset's two 3×128 actors) and ≈ 70 KB of golden data
   that a deployed image would not carry. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
