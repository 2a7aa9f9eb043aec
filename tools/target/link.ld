/* geoslew target image: 256 KiB flash at 0x08000000, 64 KiB SRAM at 0x20000000 (an
 * STM32F103RC/F303RC-class part). The stack is a fixed 8 KiB region at the top of RAM
 * (the budget is 2 KiB per entry point; the rest is margin the harness watches with a
 * painted high-water mark). There is no heap: no .heap section and no _sbrk, so any
 * newlib path that would allocate fails to link. */
ENTRY(Reset_Handler)

MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 256K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

_stack_size = 8K;
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
    .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

    .text :
    {
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*); __exidx_end = .; } > FLASH

    . = ALIGN(4);
    _sidata = LOADADDR(.data);
    .data :
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH

    .bss (NOLOAD) :
    {
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    .stack (ORIGIN(RAM) + LENGTH(RAM) - _stack_size) (NOLOAD) :
    {
        _sstack = .;
        . += _stack_size;
    } > RAM

    ASSERT(_ebss <= _sstack, "RAM overflow: .data + .bss run into the stack")

}
