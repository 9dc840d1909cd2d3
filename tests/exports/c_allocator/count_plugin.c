/* Instruction counting for the Cortex-M7 runs: a TCG plugin for qemu-system-arm (QEMU 7.2, plugin
 * API version 1). Debian ships QEMU with plugin support but neither its contrib plugins nor
 * qemu-plugin.h, so the few API functions used are declared here as that header declares them.
 *
 * Every executed guest instruction adds one to a counter (an inline add on each translated
 * instruction: exact, whatever the translation blocks). Each execution of the instruction at
 * `mark` (the entry of the harness's dodeca_count_mark()) records the counter; at exit the
 * differences between consecutive marks go to the file `out`, one a line. Arguments:
 *   -plugin file=libcount_plugin.so,mark=0xADDRESS,out=PATH
 * The count is of instructions, not cycles: QEMU models no pipeline, caches or FPU latencies. (The
 * board's own cycle counter is no alternative: QEMU 7.2's MPS2 boards model neither DEMCR nor the
 * DWT, whose CYCCNT reads 0.) */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
typedef struct qemu_info_t qemu_info_t;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int vcpu_index, void* userdata);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
struct qemu_plugin_insn* qemu_plugin_tb_get_insn(const struct qemu_plugin_tb* tb, size_t idx);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn* insn);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn* insn, enum qemu_plugin_op op, void* ptr,
                                                uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn* insn, qemu_plugin_vcpu_udata_cb_t cb,
                                            enum qemu_plugin_cb_flags flags, void* userdata);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t executed;     /* instructions so far (one vCPU) */
static uint64_t mark_address; /* the instruction whose executions are recorded */
static uint64_t* marks;
static size_t n_marks, capacity;
static char out_path[4096];

static void on_mark(unsigned int vcpu, void* userdata) {
  (void)vcpu;
  (void)userdata;
  if (n_marks == capacity) {
    capacity = capacity ? 2 * capacity : 4096;
    marks = realloc(marks, capacity * sizeof *marks);
    if (!marks) abort();
  }
  marks[n_marks++] = executed;
}

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  size_t i, n = qemu_plugin_tb_n_insns(tb);
  (void)id;
  for (i = 0; i < n; ++i) {
    struct qemu_plugin_insn* insn = qemu_plugin_tb_get_insn(tb, i);
    if (qemu_plugin_insn_vaddr(insn) == mark_address)
      qemu_plugin_register_vcpu_insn_exec_cb(insn, on_mark, QEMU_PLUGIN_CB_NO_REGS, NULL);
    qemu_plugin_register_vcpu_insn_exec_inline(insn, QEMU_PLUGIN_INLINE_ADD_U64, &executed, 1);
  }
}

static void write_counts(qemu_plugin_id_t id, void* userdata) {
  size_t i;
  FILE* f = fopen(out_path, "w");
  (void)id;
  (void)userdata;
  if (!f) return;
  for (i = 1; i < n_marks; ++i) fprintf(f, "%" PRIu64 "\n", marks[i] - marks[i - 1]);
  fclose(f);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info, int argc,
                                                               char** argv) {
  int i;
  (void)info;
  for (i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "mark=", 5) == 0) mark_address = strtoull(argv[i] + 5, NULL, 0);
    else if (strncmp(argv[i], "out=", 4) == 0) snprintf(out_path, sizeof out_path, "%s", argv[i] + 4);
  }
  if (!mark_address || !out_path[0]) return 1;
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, write_counts, NULL);
  return 0;
}
