# capsflow: the two commands of the README, plus the targets around them.
#   make demo           install deps, build (Release), run the built-in default case and plot it
#   make test           install deps, build (Release), run every test except label `slow`
#   make test-all       ... including `slow`
#   make test-sanitize  unit, restart and kill tests under AddressSanitizer + UndefinedBehaviorSanitizer
#   make docs           regenerate docs/config-reference.md from the schema
#   make bench          build and run the benchmarks (results: build/release/bench/*.json)
#   make validate       the validation runs against the literature (docs/validation.md; ~3-4 h on 2 cores,
#                       of which the ib_order group is ~45 min at 2 threads and the pairs group ~1 h)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
EXE  := build/release/apps/capsflow/capsflow

.PHONY: deps build demo test test-all test-sanitize docs bench validate clean

deps:
	bash scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

# The built-in default case (a capsule in shear flow, ~15 s on 2 cores), then its D(t), theta(t) plot.
demo: build
	$(EXE) run --out runs/demo --force --set output.every=10
	/usr/bin/python3 tools/plot_capsules.py runs/demo

test: build
	ctest --preset release -j $(JOBS)

test-all: build
	ctest --preset release-all -j $(JOBS)

test-sanitize: deps
	cmake --preset sanitize
	cmake --build --preset sanitize -j $(JOBS)
	ctest --preset sanitize -j $(JOBS)

docs: build
	$(EXE) config explain --format markdown > docs/config-reference.md

# Benchmarks (docs/performance.md): BENCH_ARGS=--benchmark_filter=... to run a subset.
bench: build
	build/release/bench/subdivision_bench --benchmark_out=build/release/bench/subdivision_bench.json \
	    --benchmark_out_format=json $(BENCH_ARGS)
	build/release/bench/membrane_bench --benchmark_out=build/release/bench/membrane_bench.json \
	    --benchmark_out_format=json $(BENCH_ARGS)
	build/release/bench/fluid_bench --benchmark_out=build/release/bench/fluid_bench.json \
	    --benchmark_out_format=json $(BENCH_ARGS)
	build/release/bench/step_bench --benchmark_out=build/release/bench/step_bench.json \
	    --benchmark_out_format=json $(BENCH_ARGS)
	build/release/bench/suspension_bench --benchmark_filter='BM_SuspensionRun/(8|74)/[12]/2' \
	    --benchmark_out=build/release/bench/suspension_bench.json --benchmark_out_format=json $(BENCH_ARGS)
	/usr/bin/python3 bench/beside_busy_core.py --case '' --t-end 6
	/usr/bin/python3 bench/beside_busy_core.py

# Validation against the literature (docs/validation.md): resumable, VALIDATE_GROUPS to pick groups,
# VALIDATE_FULL=1 adds the 128^3 resolution of the Fig. 8 study, VALIDATE_FULL=2 also 192^3. Report: runs/validate/report.md.
validate: build
	bash scripts/validate.sh $(VALIDATE_GROUPS)

clean:
	rm -rf build
