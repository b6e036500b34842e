# Bare-metal builds of the inference core and the firmware test (docs/inference.md, "Porting").
# Included by the Makefile; ARCH=cortex-m4|cortex-m7|cortex-m55|cortex-a53 sets FIRMWARE, BUILD,
# the toolchain and ARCH_FLAGS there.
#
#   make firmware ARCH=...    build-ARCH/libreschunk_infer.a, then checks that it needs nothing
#                             beyond the C library and libgcc (no C++ runtime, no atomics)
#   make firmware-test        host predictions of the test blobs, then for each target the image
#                             build-ARCH/firmware/test.elf, run under qemu-system-* with semihosting;
#                             fails on any output bit that differs from the host's
FW_DIR   := docs/examples/firmware
FW_COMMA := ,
FW_DATA  := build/firmware-data
# Debian's packages: the bare-metal compilers, the C libraries (newlib for Cortex-M, with the C++
# headers the core compiles against; picolibc for the A53), the system emulators.
FW_PACKAGES := gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev \
               g++-aarch64-linux-gnu picolibc-aarch64-linux-gnu qemu-system-arm qemu-system-aarch64
FW_TARGETS  := cortex-m4 cortex-m7 cortex-m55 cortex-a53

# Golden bundles whose trained state is the test model of the Cortex-M images (small enough for
# their RAM); the A53 image adds the paper CMU model.
FW_GOLDEN   := j3_t8_n3 h36m_real_j21_t6_n2
FW_MODELS_M := $(FW_GOLDEN)
FW_MODELS_A := $(FW_GOLDEN) cmu
# The microcontroller model (docs/models/cmu_small.rcb, under 1 MiB) on the Cortex-M7 board.
FW_MODELS_M7 := $(FW_GOLDEN) cmu_small
# The first is also built from `reschunk export --format c-array` (model.c, model.h) and run in a
# static arena of model.h's size.
FW_C_ARRAY := j3_t8_n3

firmware-tools:
	@command -v arm-none-eabi-g++ >/dev/null && command -v aarch64-linux-gnu-g++ >/dev/null && \
	  command -v qemu-system-arm >/dev/null && command -v qemu-system-aarch64 >/dev/null && \
	  [ -f /usr/lib/picolibc/aarch64-linux-gnu/picolibc.specs ] && \
	  [ -d /usr/include/newlib/c++ ] || \
	  (apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $(FW_PACKAGES))

# ---- host side: blobs, inputs and the host's predictions ----------------------------------
$(FW_DATA)/make_input: $(FW_DIR)/make_input.c src/infer/reschunk_infer.h $(if $(FIRMWARE),,$(INFER_LIB))
	@mkdir -p $(dir $@)
	$(CC) -std=c99 -Wall -Wextra -O2 -Isrc/infer $< build/libreschunk_infer.a -lm -o $@

$(FW_DATA)/%.rcb: tests/golden/%.tns $(if $(FIRMWARE),,$(APP))
	@mkdir -p $(dir $@)
	build/reschunk import --tns $< --prefix after. --out $(FW_DATA)/$*.ckpt
	build/reschunk export --checkpoint $(FW_DATA)/$*.ckpt --format blob --out $@
$(FW_DATA)/model.c: tests/golden/$(FW_C_ARRAY).tns $(FW_DATA)/$(FW_C_ARRAY).rcb $(if $(FIRMWARE),,$(APP))
	build/reschunk export --checkpoint $(FW_DATA)/$(FW_C_ARRAY).ckpt --format c-array --out $@
$(FW_DATA)/%.rcb: docs/models/%.rcb
	@mkdir -p $(dir $@)
	cp $< $@

# Input: batch 1 from a fixed generator; expected output: the host core's prediction of it
# (the documented C example, docs/examples/infer_example.c).
$(FW_DATA)/%.x.f32: $(FW_DATA)/%.rcb $(FW_DATA)/make_input
	$(FW_DATA)/make_input $< $@
$(FW_DATA)/%.y.f32: $(FW_DATA)/%.rcb $(FW_DATA)/%.x.f32 $(if $(FIRMWARE),,$(INFER_EXAMPLE))
	build/infer_example $< $(FW_DATA)/$*.x.f32 $@ 1

FW_HOST_FILES = $(foreach m,$(sort $(FW_MODELS_A) $(FW_MODELS_M7)),$(FW_DATA)/$(m).rcb $(FW_DATA)/$(m).x.f32 $(FW_DATA)/$(m).y.f32) \
                $(FW_DATA)/model.c
.PRECIOUS: $(FW_DATA)/%.rcb $(FW_DATA)/%.x.f32 $(FW_DATA)/%.y.f32

ifeq ($(FIRMWARE),)
firmware:
	@echo "usage: make firmware ARCH=cortex-m4|cortex-m7|cortex-m55|cortex-a53" >&2; exit 2

# The host's predictions first (host build), then each target's library, image and run.
firmware-test: firmware-tools
	$(MAKE) $(APP) $(INFER_EXAMPLE) $(INFER_LIB)
	$(MAKE) $(FW_HOST_FILES)
	@for t in $(FW_TARGETS); do $(MAKE) ARCH=$$t firmware-run || exit 1; done
else
# ---- one target ---------------------------------------------------------------------------
FW_OUT := $(BUILD)/firmware
ifeq ($(FIRMWARE),cortex-a53)
  FW_START  := $(FW_DIR)/start_a53.S
  FW_LD     := $(FW_DIR)/virt_a53.ld
  FW_MODELS := $(FW_MODELS_A)
  FW_QEMU   := qemu-system-aarch64 -M virt -cpu cortex-a53 -m 512M
else
  FW_START  := $(FW_DIR)/start_cortex_m.c
  FW_MODELS := $(if $(filter cortex-m7,$(FIRMWARE)),$(FW_MODELS_M7),$(FW_MODELS_M))
  FW_LD     := $(FW_DIR)/$(if $(filter cortex-m55,$(FIRMWARE)),mps3_an547.ld,mps2.ld)
  FW_BOARD_cortex-m4  := mps2-an386
  FW_BOARD_cortex-m7  := mps2-an500
  FW_BOARD_cortex-m55 := mps3-an547
  FW_QEMU   := qemu-system-arm -M $(FW_BOARD_$(FIRMWARE))
endif
FW_QEMU += -nographic -nodefaults -semihosting-config enable=on,target=native

firmware: $(INFER_LIB) $(FW_OUT)/core-check
$(INFER_OBJECTS): | firmware-tools

# The archive needs only the C library and libgcc: a C program that calls the four entry points,
# linked with them alone (no libstdc++, no libatomic), lists nothing else as undefined.
$(FW_OUT)/core-check: $(INFER_LIB) $(FW_DIR)/check_symbols.sh
	@mkdir -p $(dir $@)
	$(FW_DIR)/check_symbols.sh $(FW_TRIPLE) $(INFER_LIB) > $@.tmp && mv $@.tmp $@

# Static buffers of the image: the arena (M: most of the boards' 4 MiB of RAM; A53: the CMU model
# needs more) and the output.
FW_ARENA_BYTES := $(if $(filter cortex-a53,$(FIRMWARE)),67108864,3145728)
FW_LIBC := $(if $(filter cortex-a53,$(FIRMWARE)),--specs=picolibc.specs -lc,-lc -lm)
FW_CFLAGS := -std=c99 -Wall -Wextra -Wpedantic $(if $(filter 1,$(WERROR)),-Werror,) -O2 $(FW_FLAGS) $(filter --specs%,$(FW_LIBC)) -Isrc/infer -I$(FW_DATA) \
             -DFW_ARENA_BYTES=$(FW_ARENA_BYTES) -DFW_Y_FLOATS=16384 -DFW_C_ARRAY_MODEL='"$(FW_C_ARRAY)"'
FW_LDFLAGS := -nostartfiles -L$(FW_DIR) -T $(FW_LD) -Wl,--gc-sections -Wl,-Map=$(FW_OUT)/test.map \
              $(if $(filter cortex-a53,$(FIRMWARE)),-Wl$(FW_COMMA)--no-warn-rwx-segments,)

# The models as a table of (name, blob, input, expected output) embedded with .incbin.
$(FW_OUT)/models.S: $(FW_DIR)/models_S.sh $(FW_HOST_FILES)
	@mkdir -p $(dir $@)
	$(FW_DIR)/models_S.sh $(abspath $(FW_DATA)) $(FW_MODELS) > $@

$(FW_OUT)/test.elf: $(FW_DIR)/firmware_test.c $(FW_DIR)/semihost.c $(FW_DIR)/semihost.h $(FW_START) $(FW_LD) \
                    $(FW_OUT)/models.S $(FW_DATA)/model.c $(INFER_LIB)
	$(CC) $(FW_CFLAGS) $(FW_LDFLAGS) $(FW_START) $(FW_DIR)/firmware_test.c $(FW_DIR)/semihost.c \
	  $(FW_OUT)/models.S $(FW_DATA)/model.c $(INFER_LIB) $(filter-out --specs%,$(FW_LIBC)) -lgcc -o $@

# On the A53 the image first proves that alignment checking is on: an unaligned load must fault
# (exit status 3).
firmware-run: firmware $(FW_OUT)/test.elf
ifeq ($(FIRMWARE),cortex-a53)
	@$(FW_QEMU) -kernel $(FW_OUT)/test.elf -append unaligned-load; st=$$?; \
	  if [ $$st -ne 3 ]; then echo "cortex-a53: an unaligned load did not fault (status $$st)" >&2; exit 1; fi
endif
	$(FW_QEMU) -kernel $(FW_OUT)/test.elf
endif
