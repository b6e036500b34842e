#!/bin/sh
# The inference core's cost on the firmware targets (docs/inference.md, "Cost on bare metal"),
# from the images `make firmware-test` built: one line per target and model with
#   text, rodata  bytes of the core (libreschunk_infer.a's input sections) kept in the linked image
#                 after --gc-sections (from the linker map)
#   blob          flash for the weights; arena, stack: RAM (rc_arena_bytes at batch 1; peak stack
#                 of the test's call, by painting)
#   insns/predict instructions of one batch-1 rc_predict: a run predicting twice less a run
#                 predicting once, counted by data_tools/qemu_insn_count.c. QEMU counts
#                 instructions, not cycles.
#   insns/handle  instructions of one batch-1 rc_model_predict (the validate-once handle): a run
#                 initialising once and predicting twice less one predicting once
#   insns/init    one rc_model_init (the validation rc_predict repeats on every call): a run that
#                 only initialises the handle less a run that does nothing
#   sh data_tools/firmware_cost.sh        (after make firmware-test)
set -eu
cd "$(dirname "$0")/.."
plugin=build/qemu_insn_count.so
cc -shared -fPIC -O2 -Wall -Wextra data_tools/qemu_insn_count.c -o "$plugin"

core_bytes() {  # map kind(text|rodata): bytes of the core's kept input sections
  awk -v kind="$2" '
    function hex(h,   i, v) { v = 0; h = tolower(substr(h, 3))
      for (i = 1; i <= length(h); i++) v = v * 16 + index("0123456789abcdef", substr(h, i, 1)) - 1
      return v }
    /^Linker script and memory map/ { on = 1; next }
    !on { next }
    /^ \.[a-zA-Z_]/ { name = $1; if (NF >= 4) { addr = $2; size = $3; file = $4 } else { size = ""; next } }
    /^                0x/ && name != "" && size == "" { size = $2; file = $3 }
    size != "" {
      if (file ~ /libreschunk_infer\.a/ && (name ~ "^\\." kind "($|\\.)")) total += hex(size)
      size = ""; name = ""
    }
    END { print total + 0 }' "$1"
}

insns() {  # qemu-command args...: instructions of the run
  eval "$1" -semihosting-config enable=on,target=native,arg=test,"$2" -plugin "$plugin" -d plugin 2>&1 >/dev/null |
    awk '/^insns / { print $2 }'
}

echo "target model text rodata blob arena stack insns/predict insns/handle insns/init"
for t in cortex-m4 cortex-m7 cortex-m55 cortex-a53; do
  elf=build-$t/firmware/test.elf
  [ -f "$elf" ] || { echo "$elf missing: run make firmware-test first" >&2; exit 2; }
  case $t in
    cortex-m4) q="qemu-system-arm -M mps2-an386"; models="j3_t8_n3 h36m_real_j21_t6_n2" ;;
    cortex-m7) q="qemu-system-arm -M mps2-an500"; models="j3_t8_n3 h36m_real_j21_t6_n2 cmu_small" ;;
    cortex-m55) q="qemu-system-arm -M mps3-an547"; models="j3_t8_n3 h36m_real_j21_t6_n2" ;;
    cortex-a53) q="qemu-system-aarch64 -M virt -cpu cortex-a53 -m 512M"; models="cmu" ;;
  esac
  q="$q -nographic -nodefaults -kernel $elf"
  text=$(core_bytes "build-$t/firmware/test.map" text)
  rodata=$(core_bytes "build-$t/firmware/test.map" rodata)
  none=$(insns "$q" arg=none)
  for m in $models; do
    line=$(eval "$q" -semihosting-config enable=on,target=native,arg=test,arg=$m,arg=1 2>&1 | grep "^$m (rc_predict): ")
    blob=$(echo "$line" | sed 's/.*blob \([0-9]*\) B.*/\1/')
    arena=$(echo "$line" | sed 's/.*arena \([0-9]*\) B.*/\1/')
    stack=$(echo "$line" | sed 's/.*stack \([0-9]*\) B.*/\1/')
    one=$(insns "$q" "arg=$m,arg=1")
    two=$(insns "$q" "arg=$m,arg=2")
    handle_one=$(insns "$q" "arg=$m,arg=handle,arg=1")
    handle_two=$(insns "$q" "arg=$m,arg=handle,arg=2")
    init=$(insns "$q" "arg=$m,arg=handle,arg=0")
    echo "$t $m $text $rodata $blob $arena $stack $((two - one)) $((handle_two - handle_one)) $((init - none))"
  done
done
