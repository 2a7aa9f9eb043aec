# Bare-metal geoslew images for the processor-in-the-loop harness.
#   make -f tools/target/image.mk CORE=cortex-m3     (or cortex-m4f; run from the repo root)
# Output in build/image-$(CORE)/: geoslew.elf, geoslew.map, size.txt, stack.json.
#
# The library is configured through the project's CMakeLists.txt (its strict warning set,
# -Werror) and tools/arm-none-eabi.cmake (CPU flags, -ffunction-sections -fdata-sections),
# in a build tree of its own so that -fstack-usage / -fcallgraph-info=su and the image's
# optimisation level do not touch `make arm`'s build/$(CORE).
# OPT: -Os on Cortex-M3 (its flight step is soft-float bound: -Os costs it ~2 % more
# instructions than -O2 and brings flash from 35.5 KiB to 29.8 KiB, under the 32 KiB
# budget); -O2 on Cortex-M4F (-Os would put its flight step over 1,500 instructions).

CORE ?= cortex-m4f
OUT := build/image-$(CORE)
LIBDIR := $(OUT)/lib
TGT := tools/target

ifeq ($(CORE),cortex-m3)
CPU := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
OPT ?= -Os
else ifeq ($(CORE),cortex-m4f)
CPU := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
OPT ?= -O2
else
$(error CORE must be cortex-m3 or cortex-m4f)
endif

CC := arm-none-eabi-gcc
ANALYSIS := -fstack-usage -fcallgraph-info=su
WARN := -Wall -Wextra -Wconversion -Wdouble-promotion -Wshadow -Wstrict-prototypes -Werror
CFLAGS := $(CPU) -std=c11 $(OPT) -g $(WARN) -ffunction-sections -fdata-sections -fno-common $(ANALYSIS) -Iinclude -I$(TGT)
LDFLAGS := $(CPU) -nostartfiles --specs=nano.specs -T $(TGT)/link.ld -Wl,--gc-sections -Wl,-Map=$(OUT)/geoslew.map

LIB_SRC := $(wildcard csrc/*.c csrc/*.h include/geoslew/*.h)

.PHONY: all
all: $(OUT)/stack.json $(OUT)/size.txt

$(LIBDIR)/libgeoslew.a: $(LIB_SRC) CMakeLists.txt tools/arm-none-eabi.cmake $(TGT)/image.mk
	cmake --no-warn-unused-cli -S . -B $(LIBDIR) -DCMAKE_TOOLCHAIN_FILE=tools/arm-none-eabi.cmake -DGS_ARM_CPU=$(CORE) \
	  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_C_FLAGS_RELEASE=$(OPT) -DNDEBUG $(ANALYSIS)" >/dev/null
	cmake --build $(LIBDIR) -j2 --target geoslew_static
	touch $@

$(OUT)/main.o: $(TGT)/main.c $(TGT)/mailbox.h $(LIB_SRC) $(TGT)/image.mk
	@mkdir -p $(OUT)
	$(CC) $(CFLAGS) -c $< -o $@

$(OUT)/startup.o: $(TGT)/startup.S $(TGT)/image.mk
	@mkdir -p $(OUT)
	$(CC) $(CPU) -g -c $< -o $@

$(OUT)/geoslew.elf: $(OUT)/main.o $(OUT)/startup.o $(LIBDIR)/libgeoslew.a $(TGT)/link.ld
	$(CC) $(LDFLAGS) -o $@ $(OUT)/startup.o $(OUT)/main.o $(LIBDIR)/libgeoslew.a -lm

$(OUT)/size.txt: $(OUT)/geoslew.elf
	arm-none-eabi-size $< | tee $@

$(OUT)/stack.json: $(OUT)/geoslew.elf $(TGT)/stack_usage.py
	python3 $(TGT)/stack_usage.py --core $(CORE) --elf $< --su-dir $(OUT) --out $@
