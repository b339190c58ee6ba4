/* Start-up code and test harness for firmware_loop.c on QEMU's mps2-an386 (Cortex-M4F),
 * docs/c.md "Cortex-M4"; tools/embedded_qemu.py runs examples/embedded's controller on it too.
 * Not part of the loop: it copies .data, zeroes .bss, enables the FPU, paints the stack, calls
 * main, reads the stack's high-water mark and reports it and main's status through semihosting
 * (QEMU's -semihosting: SYS_WRITE0 to print, SYS_EXIT_EXTENDED so that main's return value is
 * QEMU's exit status). Uses no libc.
 *
 * The stack measurement: every word of the stack below the current stack pointer is set to
 * PAINT before main runs; afterwards the lowest word that no longer holds PAINT is the deepest
 * the program wrote. firmware_loop.c calls stack_after_init() (through stack.h) once the
 * controller is built: it records init's high-water mark and paints again, so that the figure
 * at the end is the loop's alone (tvsmc_panda_step and the fakes around it).
 *
 * With -DCOUNT_STEP (firmware_loop_count.elf; the sizes are of the build without it), then,
 * after main, QEMU's instruction count of each tvsmc_panda_step call on the 40 recorded ticks
 * (a controller of its own here): run with -icount shift=0, QEMU's virtual clock advances
 * 1 ns per instruction, and SysTick counts the board's 25 MHz clock of that virtual time, so one
 * SysTick count is 40 instructions. Instructions as QEMU executes them, not cycles of a real
 * Cortex-M4 (QEMU models no pipeline, wait states or FPU latency).
 */
#include "stack.h"

#include <stdint.h>
#ifdef COUNT_STEP
#include "tvsmc_panda_controller.h"
#include "ticks.h"
#endif

int main(void);

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _stack_bottom[], _stack_top[];

#define PAINT 0xC5C5C5C5u
#define GUARD 16 /* words left unpainted below the painter's own stack pointer */

static uintptr_t sp_main;    /* the stack pointer before main (reset_handler's frame above) */
static uintptr_t sp_loop;    /* main's stack pointer at stack_after_init() */
static uintptr_t deep_init;  /* the lowest word written before stack_after_init() */

/* --- semihosting --------------------------------------------------------------------------- */

static int semihost(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static void put(const char *s) { semihost(0x04, s); /* SYS_WRITE0 */ }

static void put_u(const char *label, unsigned long v, const char *unit) {
    char buf[12];
    int i = sizeof buf - 1;
    buf[i] = 0;
    do {
        buf[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v && i > 0);
    put(label);
    put(&buf[i]);
    put(unit);
}

static void __attribute__((noreturn)) semihost_exit(int status) {
    uint32_t block[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (uint32_t)status};
    semihost(0x20, block); /* SYS_EXIT_EXTENDED: QEMU exits with `status` */
    for (;;) {
    }
}

/* --- the stack ----------------------------------------------------------------------------- */

static inline uintptr_t stack_pointer(void) {
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    return sp;
}

/* Paints the stack below this function's own frame (minus a guard). */
static void __attribute__((noinline)) paint(void) {
    uint32_t *p, *end = (uint32_t *)stack_pointer() - GUARD;
    for (p = _stack_bottom; p < end; p++) *(volatile uint32_t *)p = PAINT;
}

static uintptr_t lowest_written(void) {
    const uint32_t *p = _stack_bottom;
    while (p < _stack_top && *(volatile const uint32_t *)p == PAINT) p++;
    return (uintptr_t)p;
}

void stack_after_init(uintptr_t sp) {
    deep_init = lowest_written();
    sp_loop = sp;
    paint();
}

/* --- QEMU's instruction count of tvsmc_panda_step ---------------------------------------------- */
#ifdef COUNT_STEP

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define INSNS_PER_COUNT 40 /* 1 ns per instruction (-icount shift=0), a 25 MHz SysTick */

static _Alignas(TVSMC_PANDA_CONTROLLER_ALIGN) unsigned char timed[TVSMC_PANDA_CONTROLLER_SIZE];

static int count_step(void) {
    uint32_t lo = 0xFFFFFFFFu, hi = 0, sum = 0, overhead;
    float tau[TVSMC_PANDA_N];
    int k, bad = 0;
    if (tvsmc_panda_init(timed, sizeof timed, 0) != TVSMC_PANDA_OK) return 1;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5; /* enabled, the processor clock, no interrupt */
    {
        uint32_t a = SYST_CVR, b = SYST_CVR;
        overhead = (a - b) & 0xFFFFFFu;
    }
    for (k = 0; k < TVSMC_PANDA_TICK_COUNT; k++) {
        const tvsmc_panda_tick *x = &TVSMC_PANDA_TICKS[k];
        uint32_t a, b, n;
        a = SYST_CVR;
        bad |= tvsmc_panda_step(timed, x->t, x->q, x->qd, tau, 0) != TVSMC_PANDA_OK;
        b = SYST_CVR;
        n = ((a - b) & 0xFFFFFFu) - overhead;
        sum += n;
        if (n < lo) lo = n;
        if (n > hi) hi = n;
    }
    SYST_CSR = 0;
    put_u("QEMU instructions per tvsmc_panda_step (-icount, not cycles): min ",
          (unsigned long)lo * INSNS_PER_COUNT, "");
    put_u(", mean ", (unsigned long)(sum / TVSMC_PANDA_TICK_COUNT) * INSNS_PER_COUNT, "");
    put_u(", max ", (unsigned long)hi * INSNS_PER_COUNT, " (40 ticks, +- 40)\n");
    return bad;
}
#endif

/* --- reset --------------------------------------------------------------------------------- */

void reset_handler(void) {
    uint32_t *s, *d;
    int status;
    uintptr_t deep;
    for (s = _sidata, d = _sdata; d < _edata;) *d++ = *s++;
    for (d = _sbss; d < _ebss;) *d++ = 0;
    /* CPACR: full access to CP10 and CP11 (the FPU) before any floating-point instruction. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");

    sp_main = stack_pointer();
    paint();
    status = main();
    deep = lowest_written();

    put_u("stack: main ", (unsigned long)(sp_main - (deep_init < deep ? deep_init : deep)),
          " B deepest (from the stack pointer before main)\n");
    put_u("stack: init ", (unsigned long)(sp_main - deep_init),
          " B (main's frame and what it called before after_init)\n");
    put_u("stack: loop ", (unsigned long)(sp_loop - deep),
          " B below main's frame (what main called after after_init)\n");
    put_u("stack: main's frame ", (unsigned long)(sp_main - sp_loop), " B\n");
    put_u("firmware_loop: main returned ", (unsigned long)status, "\n");
#ifdef COUNT_STEP
    if (count_step() != 0 && status == 0) status = 4;
#endif
    semihost_exit(status);
}

static void fault_handler(void) {
    put("firmware_loop: fault\n");
    semihost_exit(3);
}

/* The vector table: the initial stack pointer, reset, then NMI, HardFault, MemManage, BusFault,
 * UsageFault (the rest unused). */
__attribute__((section(".vectors"), used)) static void (*const vectors[])(void) = {
    (void (*)(void))_stack_top, reset_handler, fault_handler, fault_handler,
    fault_handler,              fault_handler, fault_handler,
};
