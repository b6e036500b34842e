#!/bin/sh
# models_S.sh DATA_DIR NAME... : assembly that embeds each model's blob, input and the host's
# prediction (DATA_DIR/NAME.rcb, .x.f32, .y.f32) with .incbin, and the table fw_models[] of
# struct fw_model (firmware_test.c) describing them.
set -eu
dir=$1
shift
for m in "$@"; do
  for part in rcb x.f32 y.f32; do [ -f "$dir/$m.$part" ] || { echo "models_S.sh: $dir/$m.$part missing" >&2; exit 2; }; done
done
echo '    .section .rodata.models, "a"'
i=0
for m in "$@"; do
  for part in rcb x.f32 y.f32; do
    echo "    .balign 16"
    echo "m${i}_$(echo $part | cut -c1): .incbin \"$dir/$m.$part\""
    echo "m${i}_$(echo $part | cut -c1)_end:"
  done
  echo "m${i}_name: .asciz \"$m\""
  i=$((i + 1))
done
# struct fw_model { const char* name; const void* blob; size_t blob_bytes; const float* x;
#                   const float* y; size_t y_count; }: pointer-sized words.
echo '    .balign 8'
echo '    .global fw_models, fw_model_count'
echo 'fw_models:'
i=0
for m in "$@"; do
  echo "    .dc.a m${i}_name, m${i}_r, m${i}_r_end - m${i}_r, m${i}_x, m${i}_y, (m${i}_y_end - m${i}_y) / 4"
  i=$((i + 1))
done
echo 'fw_model_count:'
echo "    .dc.a $#"
