# libFuzzer harnesses (fuzz/README.md), included by the top-level Makefile.
#   make fuzz-build   build every harness in the float, soft and double configurations into
#                     build/fuzz-<config>/ (installs clang + libFuzzer through apt if missing)
#   make fuzz         run each harness FUZZ_SECONDS per configuration (default 60; nice,
#                     one job), then merge the new inputs into the minimised corpora
#                     fuzz/corpus/<harness>/ (-merge=1). Logs: build/fuzz-<config>/logs/.
# `make test` replays the corpora and runs a short smoke run (tests/test_fuzz.py).

FUZZ_CC ?= clang
# harness sources and binary prefix (a campaign may build patched copies elsewhere)
FUZZ_SRC ?= fuzz
FUZZ_OUT ?= $(BUILD)/fuzz
FUZZ_CONFIGS := float soft double
FUZZ_HARNESSES := status gsmath quat coning natural spin plan planner track fsw elliptic asym plan_asym se2 build_info eigen burn ell_rj $(FUZZ_EXTRA)
FUZZ_SECONDS ?= 60
FUZZ_MAX_LEN ?= 512
FUZZ_TIMEOUT ?= 25
FUZZ_SAN := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
FUZZ_CFLAGS := -std=c11 -g -O1 -fno-omit-frame-pointer $(FUZZ_SAN) -Iinclude -I$(FUZZ_SRC) \
	-Wall -Wextra -Wno-unused-function
# the configuration is recorded in geoslew/config.h, rendered per configuration
FUZZ_CFG_float :=
FUZZ_CFG_soft := --soft
FUZZ_CFG_double := --double
FUZZ_LIB_SRC := $(wildcard csrc/*.c)
FUZZ_HDRS := $(wildcard csrc/*.h include/geoslew/*.h $(FUZZ_SRC)/*.h)
FUZZ_STAMP := $(BUILD)/fuzz-clang.ok

.PHONY: fuzz fuzz-build fuzz-clang fuzz-minimize

$(FUZZ_STAMP): tools/ensure_clang.sh
	@FUZZ_CC=$(FUZZ_CC) tools/ensure_clang.sh
	@mkdir -p $(BUILD) && touch $@

fuzz-clang: $(FUZZ_STAMP)

# one object set of the library per configuration, then one binary per harness
define FUZZ_CONFIG_RULES
$(FUZZ_OUT)-$(1)/include/geoslew/config.h: pyharness/_config_h.py cmake/geoslew_config.h.in
	python3 pyharness/_config_h.py $(FUZZ_OUT)-$(1)/include $(FUZZ_CFG_$(1))

$(FUZZ_OUT)-$(1)/lib/%.o: csrc/%.c $(FUZZ_HDRS) $(FUZZ_OUT)-$(1)/include/geoslew/config.h | $(FUZZ_STAMP)
	@mkdir -p $$(dir $$@)
	$(FUZZ_CC) -I$(FUZZ_OUT)-$(1)/include $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -c $$< -o $$@

$(FUZZ_OUT)-$(1)/fuzz_%: $(FUZZ_SRC)/fuzz_%.c $(patsubst csrc/%.c,$(FUZZ_OUT)-$(1)/lib/%.o,$(FUZZ_LIB_SRC)) $(FUZZ_HDRS)
	$(FUZZ_CC) -I$(FUZZ_OUT)-$(1)/include $(FUZZ_CFLAGS) -fsanitize=fuzzer $$< $(patsubst csrc/%.c,$(FUZZ_OUT)-$(1)/lib/%.o,$(FUZZ_LIB_SRC)) -lm -o $$@
endef
$(foreach c,$(FUZZ_CONFIGS),$(eval $(call FUZZ_CONFIG_RULES,$(c))))

FUZZ_OBJS := $(foreach c,$(FUZZ_CONFIGS),$(patsubst csrc/%.c,$(FUZZ_OUT)-$(c)/lib/%.o,$(FUZZ_LIB_SRC)))
.SECONDARY: $(FUZZ_OBJS)
FUZZ_BINS := $(foreach c,$(FUZZ_CONFIGS),$(foreach h,$(FUZZ_HARNESSES),$(FUZZ_OUT)-$(c)/fuzz_$(h)))
fuzz-build: $(FUZZ_STAMP) $(FUZZ_BINS)

fuzz: fuzz-build
	@FUZZ_SECONDS=$(FUZZ_SECONDS) FUZZ_MAX_LEN=$(FUZZ_MAX_LEN) FUZZ_TIMEOUT=$(FUZZ_TIMEOUT) \
		FUZZ_CONFIGS="$(FUZZ_CONFIGS)" FUZZ_HARNESSES="$(FUZZ_HARNESSES)" BUILD=$(BUILD) FUZZ_BIN_PREFIX=$(FUZZ_OUT) \
		nice -n 10 tools/fuzz_campaign.sh; rc=$$?; \
	BUILD=$(BUILD) FUZZ_HARNESSES="$(FUZZ_HARNESSES)" nice -n 10 tools/fuzz_minimize.sh; exit $$rc

# minimise the corpora over the three configurations (also the last step of `make fuzz`)
fuzz-minimize: fuzz-build
	@BUILD=$(BUILD) FUZZ_HARNESSES="$(FUZZ_HARNESSES)" nice -n 10 tools/fuzz_minimize.sh
