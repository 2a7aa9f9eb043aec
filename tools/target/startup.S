/* Bare-metal startup for the geoslew target image (Cortex-M3 / Cortex-M4F).
 *
 * Vector table at the start of flash (initial SP, reset handler, the ARMv7-M fault and
 * system vectors). The reset handler sets SP (for loaders that jump straight here instead
 * of taking a hardware reset), copies .data from flash to RAM, zeroes .bss, grants full
 * access to the FPU (CPACR cp10/cp11) on an FPU build, calls main() and, should main ever
 * return, stops on a breakpoint. Every unexpected exception stops on a breakpoint too,
 * with its vector number in r0, so the harness sees it instead of spinning. */

    .syntax unified
    .thumb

    .section .isr_vector, "a", %progbits
    .align 2
    .global gs_vectors
    .type gs_vectors, %object
gs_vectors:
    .word _estack
    .word Reset_Handler
    .word NMI_Handler
    .word HardFault_Handler
    .word MemManage_Handler
    .word BusFault_Handler
    .word UsageFault_Handler
    .word 0, 0, 0, 0
    .word SVC_Handler
    .word DebugMon_Handler
    .word 0
    .word PendSV_Handler
    .word SysTick_Handler
    .size gs_vectors, . - gs_vectors

    .text
    .thumb_func
    .global Reset_Handler
    .type Reset_Handler, %function
Reset_Handler:
    ldr r0, =_estack
    mov sp, r0
    /* copy .data initialisers from flash */
    ldr r1, =_sidata
    ldr r2, =_sdata
    ldr r3, =_edata
1:  cmp r2, r3
    bhs 2f
    ldr r0, [r1], #4
    str r0, [r2], #4
    b 1b
2:  /* zero .bss */
    ldr r2, =_sbss
    ldr r3, =_ebss
    movs r0, #0
3:  cmp r2, r3
    bhs 4f
    str r0, [r2], #4
    b 3b
4:
#if defined(__ARM_FP)
    /* CPACR (0xE000ED88): full access to cp10 and cp11 */
    ldr r1, =0xE000ED88
    ldr r0, [r1]
    orr r0, r0, #(0xF << 20)
    str r0, [r1]
    dsb
    isb
#endif
    bl main
5:  bkpt #1
    b 5b
    .size Reset_Handler, . - Reset_Handler

/* Unexpected exceptions: r0 = IPSR (vector number), then a breakpoint. */
    .thumb_func
    .global gs_fault_handler
    .type gs_fault_handler, %function
gs_fault_handler:
    mrs r0, ipsr
6:  bkpt #2
    b 6b
    .size gs_fault_handler, . - gs_fault_handler

    .weak NMI_Handler, HardFault_Handler, MemManage_Handler, BusFault_Handler
    .weak UsageFault_Handler, SVC_Handler, DebugMon_Handler, PendSV_Handler, SysTick_Handler
    .thumb_set NMI_Handler, gs_fault_handler
    .thumb_set HardFault_Handler, gs_fault_handler
    .thumb_set MemManage_Handler, gs_fault_handler
    .thumb_set BusFault_Handler, gs_fault_handler
    .thumb_set UsageFault_Handler, gs_fault_handler
    .thumb_set SVC_Handler, gs_fault_handler
    .thumb_set DebugMon_Handler, gs_fault_handler
    .thumb_set PendSV_Handler, gs_fault_handler
    .thumb_set SysTick_Handler, gs_fault_handler

/* The harness's stop point: main calls this between commands; the emulator stops on its
 * first instruction and resumes at the `bx lr`. On hardware a debugger does the same. */
    .thumb_func
    .global gs_target_wait
    .type gs_target_wait, %function
gs_target_wait:
    bkpt #0
    bx lr
    .size gs_target_wait, . - gs_target_wait
