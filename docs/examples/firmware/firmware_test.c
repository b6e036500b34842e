/* The firmware test (make firmware-test, docs/inference.md "Porting"): for each embedded model,
 * the one-shot rc_predict and the validate-once handle (rc_model_init, then rc_model_predict) on
 * the embedded input with a static arena, every output bit of both compared with the host's
 * prediction of the same blob and input; exit status 0 only if all are equal.
 *
 *   semihosting command line:
 *     PROGRAM                        every model, both entry points, once
 *     PROGRAM MODEL REPEAT           only MODEL: REPEAT rc_predict calls (0: rc_blob_info and
 *                                    rc_arena_bytes only)
 *     PROGRAM MODEL handle REPEAT    only MODEL: one rc_model_init, then REPEAT rc_model_predict
 *                                    calls (0: the rc_model_init alone)
 *     PROGRAM unaligned-load         one unaligned 4-byte load, which must fault on the A53
 *   Instruction counts come from the difference of two runs (data_tools/qemu_insn_count.c,
 *   data_tools/firmware_cost.sh).
 *
 * Also printed per model: the arena rc_arena_bytes asks for and the peak stack of the call, from
 * painting the free stack with a pattern and finding the deepest word that changed. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "model.h" /* reschunk export --format c-array: the small model as a C array */
#include "reschunk_infer.h"
#include "semihost.h"

struct fw_model {
  const char* name;
  const void* blob;
  size_t blob_bytes;
  const float* x;
  const float* y;
  size_t y_count;
};
extern const struct fw_model fw_models[];
extern const size_t fw_model_count;
extern uint32_t __stack_bottom[], __stack_top[];

static unsigned char arena[FW_ARENA_BYTES] __attribute__((aligned(RC_ARENA_ALIGN)));
/* The arena a firmware would declare for the C-array model: exactly model.h's size. */
static unsigned char model_arena[RESCHUNK_MODEL_ARENA_BYTES] __attribute__((aligned(RC_ARENA_ALIGN)));
static float y[FW_Y_FLOATS];

#define STACK_PAINT 0xA5A5A5A5u

/* Paints the stack below the caller's frame (less a margin for this call). */
__attribute__((noinline)) static void paint_stack(void) {
  volatile uint32_t here = 0;
  const uintptr_t end = (uintptr_t)&here - 256;
  uint32_t* p;
  for (p = __stack_bottom; (uintptr_t)p < end; ++p) *p = STACK_PAINT;
}

static size_t stack_peak_bytes(void) {
  const uint32_t* p = __stack_bottom;
  while (p < __stack_top && *p == STACK_PAINT) ++p;
  return (size_t)((const unsigned char*)__stack_top - (const unsigned char*)p);
}

static unsigned bits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}

static int report_error(const char* call, int rc) {
  sh_puts(": ");
  sh_puts(call);
  sh_puts(": ");
  sh_puts(rc_error_string(rc));
  sh_puts("\n");
  return 1;
}

/* Predicts m's input from `blob` with the arena given, through the one-shot rc_predict or (with
 * `use_handle`) one rc_model_init and rc_model_predict: 0 if every output bit matches m's host
 * prediction, 1 otherwise (with the first differences printed). */
static int run_model(const struct fw_model* m, const void* blob, size_t blob_bytes, unsigned char* work,
                     size_t work_bytes, int use_handle, unsigned long repeat) {
  rc_info info;
  rc_model model;
  size_t need, i, differ = 0;
  unsigned long r;
  int rc;
  if (use_handle) {
    sh_puts(" (rc_model_predict)");
    if ((rc = rc_model_init(&model, blob, blob_bytes)) != RC_OK) return report_error("rc_model_init", rc);
    if (repeat == 0) { /* validation only: the one rc_model_init (data_tools/firmware_cost.sh) */
      sh_puts("\n");
      return 0;
    }
    if ((rc = rc_model_info(&model, &info)) != RC_OK) return report_error("rc_model_info", rc);
    need = rc_model_arena_bytes(&model, 1);
  } else {
    sh_puts(" (rc_predict)");
    if ((rc = rc_blob_info(blob, blob_bytes, &info)) != RC_OK) return report_error("rc_blob_info", rc);
    need = rc_arena_bytes(blob, blob_bytes, 1);
  }
  sh_puts(": blob ");
  sh_put_uint(blob_bytes);
  sh_puts(" B, arena ");
  sh_put_uint(need);
  sh_puts(" B");
  if (need == 0 || need > work_bytes || m->y_count > FW_Y_FLOATS ||
      m->y_count != (size_t)info.nodes * (size_t)info.t_out) {
    sh_puts(": does not fit the static buffers of this image\n");
    return 1;
  }
  if (repeat == 0) { /* validation only (data_tools/firmware_cost.sh) */
    sh_puts("\n");
    return 0;
  }
  paint_stack();
  memset(y, 0, sizeof y); /* so that a call that writes nothing cannot pass on an earlier call's y */
  for (r = 0; r < repeat; ++r) {
    if (use_handle) {
      if ((rc = rc_model_predict(&model, work, work_bytes, m->x, 1, y)) != RC_OK)
        return report_error("rc_model_predict", rc);
    } else if ((rc = rc_predict(blob, blob_bytes, work, work_bytes, m->x, 1, y)) != RC_OK) {
      return report_error("rc_predict", rc);
    }
  }
  sh_puts(", stack ");
  sh_put_uint(stack_peak_bytes());
  sh_puts(" B");
  for (i = 0; i < m->y_count; ++i) {
    if (bits(y[i]) == bits(m->y[i])) continue;
    if (differ++ < 5) {
      sh_puts("\n  output ");
      sh_put_uint(i);
      sh_puts(": ");
      sh_put_hex(bits(y[i]));
      sh_puts(" host ");
      sh_put_hex(bits(m->y[i]));
    }
  }
  sh_puts(differ ? "\n  DIFFERENT: " : ": ");
  sh_put_uint(m->y_count - differ);
  sh_puts(" of ");
  sh_put_uint(m->y_count);
  sh_puts(" outputs bit-identical to the host\n");
  return differ != 0;
}

int main(void) {
  const char* cmd = sh_cmdline();
  char only[64] = "";
  unsigned long repeat = 1;
  size_t i, n = 0, ran = 0;
  int failed = 0, both = 1, use_handle = 0;
  /* "PROGRAM [MODEL [[handle] REPEAT]]" */
  while (*cmd && *cmd != ' ') ++cmd;
  while (*cmd == ' ') ++cmd;
  while (*cmd && *cmd != ' ' && n + 1 < sizeof only) only[n++] = *cmd++;
  only[n] = '\0';
  while (*cmd == ' ') ++cmd;
  if (strncmp(cmd, "handle", 6) == 0) {
    use_handle = 1;
    cmd += 6;
    while (*cmd == ' ') ++cmd;
  }
  if (*cmd) {
    both = 0;
    repeat = 0;
    while (*cmd >= '0' && *cmd <= '9') repeat = repeat * 10 + (unsigned long)(*cmd++ - '0');
  }
#if defined(__aarch64__)
  if (strcmp(only, "unaligned-load") == 0) { /* must fault: alignment checking is on */
    static uint32_t words[2];
    const unsigned char* at = (const unsigned char*)words + 1;
    unsigned long v;
    /* In assembly: C would let the compiler see the misalignment and load byte by byte. */
    __asm__ volatile("ldr %w0, [%1]" : "=r"(v) : "r"(at) : "memory");
    sh_puts("unaligned load: ");
    sh_put_hex(v);
    sh_puts(" (no fault)\n");
    return 1;
  }
#endif
  for (i = 0; i < fw_model_count; ++i) {
    const struct fw_model* m = &fw_models[i];
    if (only[0] && strcmp(only, m->name) != 0) continue;
    int h;
    for (h = both ? 0 : use_handle; h <= (both ? 1 : use_handle); ++h) {
      sh_puts(m->name);
      failed |= run_model(m, m->blob, m->blob_bytes, arena, sizeof arena, h, repeat);
      if (!only[0] && strcmp(m->name, FW_C_ARRAY_MODEL) == 0) { /* the blob from model.c, model.h's arena */
        sh_puts(m->name);
        sh_puts(" as model.c with model.h's arena (");
        sh_put_uint(sizeof model_arena);
        sh_puts(" B)");
        failed |= run_model(m, reschunk_model, reschunk_model_bytes, model_arena, sizeof model_arena, h, repeat);
      }
    }
    ++ran;
  }
  if (ran == 0) {
    sh_puts("no model named ");
    sh_puts(only);
    sh_puts("\n");
    return 2;
  }
  sh_puts(failed ? "firmware test FAILED\n" : "firmware test passed\n");
  return failed;
}

#if defined(__aarch64__)
/* The A53's exception vectors (start_a53.S) come here: any exception is a fault. */
void a53_fault(unsigned long esr, unsigned long elr, unsigned long far) __attribute__((noreturn));
void a53_fault(unsigned long esr, unsigned long elr, unsigned long far) {
  sh_puts("FAULT esr=");
  sh_put_hex(esr);
  sh_puts(" elr=");
  sh_put_hex(elr);
  sh_puts(" far=");
  sh_put_hex(far);
  sh_puts("\n");
  sh_exit(3);
}
#endif
