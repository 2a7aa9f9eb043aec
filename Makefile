# geoslew: `make demo` runs the main job, `make test` the test suite. Each sets itself up
# on a fresh machine: a local .venv with the pip packages, the cffi extension, and the ARM
# cross toolchain through apt when it is missing.

PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.geoslew-installed
EXT_STAMP := $(VENV)/.geoslew-ext
C_SOURCES := $(wildcard csrc/*.c csrc/*.h include/geoslew/*.h) cmake/geoslew_config.h.in CMakeLists.txt
BUILD := build
CMAKE_STRICT := -DCMAKE_BUILD_TYPE=Release

.PHONY: all setup ext toolchain host double arm image test demo bench bench-plan bench-cli docs bench-plan-asym clean

all: host

$(STAMP): pyproject.toml setup.py
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q --upgrade pip
	$(VENV)/bin/pip install -q -e ".[test,pil,igrf]"
	touch $(STAMP) $(EXT_STAMP)

# Rebuild the cffi extensions whenever the C sources or the cdef change: objects and the
# generated config.h under build/ffi/, the extensions copied into pyharness/ with the same
# names `pip install` gives them (stale ones of another naming scheme removed); and the
# harness-side compiled plant (pyharness/csim, issue 11).
$(EXT_STAMP): $(STAMP) $(C_SOURCES) pyharness/cdef.h pyharness/_build_ffi.py pyharness/csim/plant_rhs.c pyharness/csim/_build.py
	$(PY) pyharness/_build_ffi.py >/dev/null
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

test: setup host double arm image fuzz-build
	$(PY) -m pytest -q

demo: setup
	$(VENV)/bin/geoslew demo

# Planner benchmark: 1000 seeded manoeuvres against the scipy global method (figures + JSON).
bench-plan: setup
	$(PY) tools/bench_plan.py --n 1000 --de-n 20 --out out/bench_plan.json

# ---- packaging (issue 16) -----------------------------------------------------------------
# C API reference (Doxygen, installed through apt when missing) into build/docs/html, with
# warnings as errors: every public function documents its parameters and return.
docs:
	@tools/ensure_doxygen.sh
	@mkdir -p $(BUILD)/docs
	@doxygen docs/Doxyfile || { sed 's|^$(CURDIR)/||' $(BUILD)/docs/warnings.log; \
	  echo "make docs: $$(wc -l < $(BUILD)/docs/warnings.log) Doxygen warnings (docs/Doxyfile: warnings are errors)" >&2; exit 1; }
	@echo "C API reference: $(BUILD)/docs/html/index.html"

# Start-up time of the command line (benchmark figure; `geoslew --help` target 0.5 s).
bench-cli: setup
	$(PY) tools/bench_cli.py --n 7
# Asymmetric-body planner benchmark (issue 13): spacecraft B, C planner vs multi-start
# least-squares reference, same run (figures + JSON; long: ~6 s of reference per manoeuvre).
bench-plan-asym: setup
	$(PY) tools/bench_plan_asym.py --n 1000 --starts 16 --out out/bench_plan_asym.json
# SE(2) robot planner benchmark (issue 15): 1000 seeded reachable targets, C double/float/soft
# against the reference search, and the thesis's obstacle case (figures + JSON; minutes).
.PHONY: bench-se2
bench-se2: setup
	$(PY) tools/bench_se2.py --n 1000 --json out/bench_se2.json

clean:
	rm -rf $(BUILD) pyharness/_geoslew_*.so pyharness/_geoslew_*.c pyharness/_geoslew_*.o csrc/*.o pyharness/csim/_plant_c.*

# -- issue 10: coverage gate and static analysis ------------------------------------------
# `make coverage`: the cffi extensions built with gcov (-O0 --coverage), one directory per
# configuration under build/coverage/, the suite run on them, gcovr's per-file line and
# branch figures for csrc/ (tools/coverage.py; exceptions in tools/coverage_exceptions.md).
# `make lint`: cppcheck with its MISRA C:2012 addon (installed through apt when missing),
# counts per rule and file, gate on the serious rules (tools/lint.py, deviations in
# tools/misra_deviations.txt).
.PHONY: coverage lint
COV_STAMP := $(VENV)/.geoslew-coverage

$(COV_STAMP): $(STAMP)
	$(VENV)/bin/pip install -q -e ".[test,pil,igrf,coverage]"
	touch $(COV_STAMP)

coverage: setup $(COV_STAMP) host double arm image
	$(PY) tools/coverage.py --json out/coverage.json

lint:
	@tools/ensure_cppcheck.sh
	$(PYTHON) tools/lint.py --json out/lint.json

# --- fuzzing (issue 10, fuzz/README.md): fuzz-build, fuzz -----------------------------
include fuzz/fuzz.mk

# Issue 11: the dispersed Monte Carlo campaigns (nominal 1000 runs per vehicle and controller,
# every dispersion class on nanosat_A, 1-vs-2-worker throughput) and the plant speed benchmark.
CAMPAIGN_N ?= 1000
CAMPAIGN_N_CLASS ?= 100
.PHONY: campaign bench-plant
campaign: setup
	$(PY) tools/run_campaigns.py --n $(CAMPAIGN_N) --n-class $(CAMPAIGN_N_CLASS) --out out/campaign

bench-plant: setup
	$(PY) tools/bench_plant.py


# issue 14 items 4 and 5 (spin57): Table 5.7 with every reading of the pure-spin benchmark
# (about a minute) and the Section 5.6 actuator study over the 16 sail cases (several minutes)
.PHONY: table-5-7 table-actuators
table-5-7: setup
	mkdir -p out/issue14
	$(PY) -m pyharness table 5.7 --csv out/issue14/table_5_7.csv --plot out/issue14
table-actuators: setup
	mkdir -p out/issue14
	$(PY) -m pyharness table actuators --csv out/issue14/actuators.csv --plot out/issue14

# Solar sails (issue 14): Tables 5.4 and 5.6, all 16 SR cases (spin repointing, pure spin,
# quaternion feedback), CSV, JSON and per-case plots under out/sails/ (README "Solar sails").
.PHONY: table-sails
table-sails: setup
	mkdir -p out/sails
	$(VENV)/bin/geoslew table 5.4 --csv out/sails/table_5.4.csv --plot out/sails/plots
	$(VENV)/bin/geoslew table 5.6 --csv out/sails/table_5.6.csv --plot out/sails/plots

# Issue 14 item 4 (psthesis): the P.S. column of Tables 5.4 / 5.6 (the thesis's pure-spin benchmark,
# spin target from t = 0) and its readings one factor at a time (gains, spin phase, actuator
# limits, frame), the eigen-axis extra; out/sails/pure_spin_readings.json (a few minutes).
.PHONY: table-sails-ps
table-sails-ps: setup
	mkdir -p out/sails
	$(PY) tools/sail_pure_spin_readings.py --json out/sails/pure_spin_readings.json

# Issue 12 item 2: the eigen-axis controller's closed-loop figures (NM-A..E and seeded random
# manoeuvres, both environments; README "Eigen-axis controller").
.PHONY: eigen-figures
eigen-figures: setup
	$(PY) tools/eigen_figures.py --json out/eigen_figures.json

# Issue 12 item 1: the optimal execution of natural motion. campaign-optimal: 20 seeded random
# manoeuvres of nanosat_A flown with the optimal and the tau execution against the numerical
# optimum (one IPOPT solve each, about 2 minutes; out/optimal_execution_campaign.jsonl);
# bench-optimal: its flight steps on the emulated cores (out/bench_optimal_execution.json).
.PHONY: campaign-optimal bench-optimal
campaign-optimal: setup
	$(PY) tools/optimal_execution_campaign.py --n 20 --seed 12 --roots-only
	$(PY) tools/optimal_execution_campaign.py --n 20 --seed 12 --out out/optimal_execution_campaign.jsonl

bench-optimal: setup image
	$(PY) tools/bench_optimal_execution.py --out out/bench_optimal_execution.json

# Issues 10/14 (srplan): the sail planning modes on the emulated cores, every SR case in every mode
# the flight module offers for sails (sail family, full-attitude spin, pure spin, spin target):
# flight_step_while_planning and the planner's plan_modes (sail_family, sail_attitude), worst per
# mode per core (README "Solar sails: full-attitude spin plans"; some minutes; make test runs
# tests/test_pil_fsw_planning.py's SR-D/2 and SR-F/2 subset).
SR_CASES := SR-A/1,SR-A/2,SR-B/1,SR-B/2,SR-C/1,SR-C/2,SR-D/1,SR-D/2,SR-E/1,SR-E/2,SR-F/1,SR-F/2,SR-G/1,SR-G/2,SR-H/1,SR-H/2
.PHONY: bench-sails
bench-sails: setup image
	@mkdir -p out
	$(PY) tools/bench_sail_planning.py --cases $(SR_CASES) --out out/bench_sails.json

# Issue 14 (srdfair): where the torque goes when nothing is to be repointed, SR-D/1 and SR-D/2
# flown by spin repointing and quaternion feedback to the spin state, IN per flight-module phase
# (README "Solar sails: the nil-swing cases like for like"; about a minute).
.PHONY: nil-swing-phases
nil-swing-phases: setup
	@mkdir -p out
	$(PY) tools/nil_swing_phases.py SR-D/1 SR-D/2 --out out/nil_swing_phases.json

# Issue 14 (fullatt): every SR case flown in several readings of the thesis's text (sail family,
# full attitude, the thesis's gains, rate limit, integral action, frame, control rate, tau, start
# at rest, no disturbance; the least-F2 plan on the harness; a gain sweep), ours against the
# thesis's S.R. IN (README "Solar sails: our readings against the thesis's figures"; ~20-25 minutes;
# out/sail_readings.json and a markdown table on stdout; not in make test).
.PHONY: sail-readings
sail-readings: setup
	@mkdir -p out
	$(PY) tools/sail_readings.py --json out/sail_readings.json

# Issue 14 (whyqf): why the rate-limited QF to the spin state costs less IN than spin repointing,
# per SR case and flight phase, one factor at a time (tools/sr_vs_qf.py: 5 runs per case, about
# 3 minutes on one core; JSON out/sr_vs_qf.json, markdown table on stdout; README "Solar sails:
# where spin repointing loses to rate-limited quaternion feedback").
.PHONY: sr-vs-qf
sr-vs-qf: setup
	@mkdir -p out
	$(PY) tools/sr_vs_qf.py --json out/sr_vs_qf.json

# Issue 14 (f1why, session 7): SR-F/1 S.R. and SR-D P.S. against the thesis (least-impulse
# arithmetic, IN integrands, the flipped SR-D target, scalar-last quaternions, F's swing, F/1's
# least-F2 root on the thesis's actuator, the P.S. error's sign and torque bound; about 5 minutes
# of CPU; out/sail_thesis_ratios.json and markdown tables on stdout; README "Solar sails: SR-F/1
# and SR-D/1 P.S. against the thesis"; not in make test).
.PHONY: sail-thesis-ratios
sail-thesis-ratios: setup
	@mkdir -p out
	$(PY) tools/sail_thesis_ratios.py --json out/sail_thesis_ratios.json
