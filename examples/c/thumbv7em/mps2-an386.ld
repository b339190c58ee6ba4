/* QEMU's mps2-an386 (Cortex-M4F; docs/c.md, "Cortex-M4"): the code and its constants in
 * SSRAM1 at 0 (the vector table first), data, bss and the stack in SSRAM2 at 0x20000000. */
MEMORY
{
    CODE (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
STACK_SIZE = 64K; /* painted by startup.c; the measured high-water mark is far below */
ENTRY(reset_handler)

SECTIONS
{
    .text : {
        KEEP(*(.vectors))
        *(.text .text.*)
    } > CODE
    .rodata : { *(.rodata .rodata.*) } > CODE
    .ARM.exidx : { *(.ARM.exidx .ARM.exidx.*) } > CODE
    .data : {
        . = ALIGN(4);
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > CODE
    _sidata = LOADADDR(.data);
    .bss (NOLOAD) : {
        . = ALIGN(4);
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM
    .stack (NOLOAD) : {
        . = ALIGN(8);
        _stack_bottom = .;
        . += STACK_SIZE;
        _stack_top = .;
    } > RAM
    /* rustc -Z emit-stack-sizes: (address, ULEB128 frame size) per function, not loaded, for
     * tools/thumbv7em_report.py. No KEEP: it would make every function it names a root of
     * --gc-sections (the whole of core, libm and compiler-builtins stayed: 556 kB of text). */
    .stack_sizes (INFO) : { *(.stack_sizes) }
}
