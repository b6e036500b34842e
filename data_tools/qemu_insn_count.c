/* A QEMU TCG plugin that counts the guest instructions executed, printed at exit as
 * "insns N" (to QEMU's log, stderr by default). QEMU counts instructions, not cycles: no
 * pipeline, cache, wait-state or FPU latency is modelled.
 *
 *   cc -shared -fPIC -O2 data_tools/qemu_insn_count.c -o build/qemu_insn_count.so
 *   qemu-system-arm ... -plugin build/qemu_insn_count.so -d plugin
 *
 * Each translated block adds its instruction count when it starts executing; a block left early
 * (an exception, a semihosting trap) counts whole, so compare two runs that differ only in the
 * work to measure (data_tools/firmware_cost.sh: one prediction vs two).
 *
 * The plugin interface (QEMU 7.2, plugin API version 1), declared here for the five calls used so
 * that no QEMU headers are needed; the symbols are resolved from the QEMU binary at load time. */
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_info_t;
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 = 0 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);

void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op, void* ptr,
                                              uint64_t imm);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);
void qemu_plugin_outs(const char* string);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t insns; /* one vCPU on every board used here */

static void on_translate(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &insns, qemu_plugin_tb_n_insns(tb));
}

static void on_exit(qemu_plugin_id_t id, void* userdata) {
  char line[64];
  (void)id, (void)userdata;
  snprintf(line, sizeof line, "insns %" PRIu64 "\n", insns);
  qemu_plugin_outs(line);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const struct qemu_info_t* info,
                                                               int argc, char** argv) {
  (void)info, (void)argc, (void)argv;
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_translate);
  qemu_plugin_register_atexit_cb(id, on_exit, NULL);
  return 0;
}
