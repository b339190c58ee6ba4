/* firmware_loop.c's hook on the Cortex-M4 harness (startup.c; FIRMWARE_LOOP_HOOKS=\"stack.h\"):
 * after_init() hands main's stack pointer to the stack measurement. */
#ifndef FIRMWARE_LOOP_STACK_H
#define FIRMWARE_LOOP_STACK_H
#include <stdint.h>
void stack_after_init(uintptr_t sp);
#define after_init()                                                                            \
    do {                                                                                        \
        uintptr_t sp_;                                                                          \
        __asm__ volatile("mov %0, sp" : "=r"(sp_));                                             \
        stack_after_init(sp_);                                                                  \
    } while (0)
#endif
