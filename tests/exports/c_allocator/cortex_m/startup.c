/* Reset code of the Cortex-M7 test image (qemu-system-arm -M mps2-an500): the vector table, the
 * copy of .data to RAM, the zeroing of .bss, the FPU switched on, main() and a semihosting exit
 * with main's status. */
#include <stdint.h>

#include "semihosting.h"

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
int main(void);

void Reset_Handler(void);
void Fault_Handler(void);

/* Initial stack pointer, reset, then every other exception to the fault handler. */
__attribute__((section(".isr_vector"), used)) void (*const dodeca_vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler,              0,             0,             0,             0,             Fault_Handler,
    Fault_Handler,              0,             Fault_Handler, Fault_Handler};

void Reset_Handler(void) {
  uint32_t* src = &_sidata;
  uint32_t* dst;
  for (dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  /* CPACR: full access to the coprocessors CP10 and CP11 (the FPU). */
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
  semihosting_exit(main());
}

void Fault_Handler(void) { semihosting_exit(99); }
