# geoslew: `make demo` runs the main job, `make test` the test suite. Each sets itself up
# on a fresh machine: a local .venv with the pip packages, the cffi extension, and the ARM
# cross toolchain through apt when it is missing.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.geoslew-installed
EXT_STAMP := $(VENV)/.geoslew-ext
C_SOURCES := $(wildcard csrc/*.c csrc/*.h include/geoslew/*.h)
BUILD := build
CMAKE_STRICT := -DCMAKE_BUILD_TYPE=Release

.PHONY: all setup ext toolchain host double arm image test demo bench bench-plan clean

all: host

$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e ".[test,pil,igrf]"
	touch $(STAMP) $(EXT_STAMP)

# Rebuild the cffi extension in place whenever the C sources or the cdef change.
$(EXT_STAMP): $(STAMP) $(C_SOURCES) pyharness/cdef.h pyharness/_build_ffi.py pyharness/csim/plant_rhs.c pyharness/csim/_build.py
	$(PY) -c "import sys; sys.path.insert(0, 'pyharness'); import _build_ffi as b; [f.compile(tmpdir='.', verbose=False) for f in (b.ffi_float, b.ffi_soft, b.ffi_double)]"
	$(PY) pyharness/csim/_build.py
	touch $(EXT_STAMP)

setup: $(EXT_STAMP)
ext: $(EXT_STAMP)

toolchain:
	@tools/ensure_toolchain.sh

host:
	cmake -S . -B $(BUILD)/host $(CMAKE_STRICT) >/dev/null
	cmake --build $(BUILD)/host -j2

double:
	cmake -S . -B $(BUILD)/host-double $(CMAKE_STRICT) -DGS_REAL_DOUBLE=ON >/dev/null
	cmake --build $(BUILD)/host-double -j2

arm: toolchain
	cmake -S . -B $(BUILD)/cortex-m3 $(CMAKE_STRICT) -DCMAKE_TOOLCHAIN_FILE=tools/arm-none-eabi.cmake -DGS_ARM_CPU=cortex-m3 >/dev/null
	cmake --build $(BUILD)/cortex-m3 -j2
	cmake -S . -B $(BUILD)/cortex-m4f $(CMAKE_STRICT) -DCMAKE_TOOLCHAIN_FILE=tools/arm-none-eabi.cmake -DGS_ARM_CPU=cortex-m4f >/dev/null
	cmake --build $(BUILD)/cortex-m4f -j2

# Bare-metal images for processor-in-the-loop (tools/target/): build/image-<core>/geoslew.elf
# plus size.txt and stack.json (worst stack per entry point).
image: toolchain
	$(MAKE) -f tools/target/image.mk CORE=cortex-m3
	$(MAKE) -f tools/target/image.mk CORE=cortex-m4f

test: setup host double arm image
	$(PY) -m pytest -q

demo: setup
	$(VENV)/bin/geoslew demo

# Planner benchmark: 1000 seeded manoeuvres against the scipy global method (figures + JSON).
bench-plan: setup
	$(PY) tools/bench_plan.py --n 1000 --de-n 20 --out out/bench_plan.json

# Issue 11: the dispersed Monte Carlo campaigns (nominal 1000 runs per vehicle and controller,
# every dispersion class on nanosat_A, 1-vs-2-worker throughput) and the plant speed benchmark.
CAMPAIGN_N ?= 1000
CAMPAIGN_N_CLASS ?= 100
.PHONY: campaign bench-plant
campaign: setup
	$(PY) tools/run_campaigns.py --n $(CAMPAIGN_N) --n-class $(CAMPAIGN_N_CLASS) --out out/campaign

bench-plant: setup
	$(PY) tools/bench_plant.py

clean:
	rm -rf $(BUILD) pyharness/_geoslew_*.so pyharness/_geoslew_*.c pyharness/_geoslew_*.o pyharness/csim/_plant_c.*
