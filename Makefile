# Prehend: the two-command quick start is `make run` and `make test`.
JOBS  ?= 2
BUILD ?= build
ASAN  ?= build-asan
CMAKE_FLAGS ?=

.PHONY: deps configure build run test test-asan bench format clean web dataset dataset-update default-model feature-ablation crowd-ablation fuzz test-fuzz

deps:
	@scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure web
	@cmake --build $(BUILD) -j$(JOBS)

# The web pages (three.js, bundled by esbuild) into web/dist, served by `prehend serve`. npm ci
# runs only when the lock file changed, the bundle only when a source changed.
WEB_SRC := $(wildcard web/src/* web/pages/* web/views/*) web/build.mjs web/package.json
web: web/dist/index.html

web/node_modules/.package-lock.json: web/package-lock.json | deps
	cd web && npm ci --no-audit --no-fund

web/dist/index.html: web/node_modules/.package-lock.json $(WEB_SRC)
	cd web && npm run build

# The main job: the top 5 two-hand grasps on the bundled part with the bundled model
# (models/default.model.json, trained on the synthetic crowd), as a table, JSON, viewer, picture.
# It builds only the `prehend` command and the web bundle; `make test` builds the rest.
run: configure web
	@cmake --build $(BUILD) -j$(JOBS) --target prehend
	@mkdir -p out
	$(BUILD)/bin/prehend predict examples/housing.step --mass 3 --json out/predict.json --html out/predict.html --png out/predict.png
	@# issue 15: --mass 3, a hollow housing of about 3 kg (the STEP solid is filled: ABS x its volume is 20 kg)
	@echo "wrote out/predict.json, out/predict.html (open it in a browser) and out/predict.png"

# The whole suite, then the parsers' malformed-input corpus again under ASan + UBSan, then
# the fuzz targets' corpus replay and a short run of each.
test: build test-asan test-fuzz
	@scripts/fetch-test-models
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

test-asan: configure
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O1 -DPREHEND_SANITIZE=ON -DPREHEND_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(ASAN) -j$(JOBS) --target prehend prehend_cli_tests
	ASAN_OPTIONS=detect_leaks=0 ctest --test-dir $(ASAN) --output-on-failure -j$(JOBS) -R 'Malformed|Odd'

# ---- fuzzing (issue 17, docs/testing.md "Fuzzing"): libFuzzer from Debian's clang, a minimal
# build of only the harnesses' sources in $(FUZZ_BUILD). `make fuzz` runs each target for
# FUZZ_SECONDS; `make test` replays the seeds and every former crash, then runs each target
# for FUZZ_TEST_SECONDS.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 600
FUZZ_TEST_SECONDS ?= 20
# The model-file and recogniser targets link the main build's learn, features, physics and
# geometry libraries (code their loaders never reach, uninstrumented): those are built first.
fuzz-build: configure
	@cmake --build $(BUILD) -j$(JOBS) --target prehend_learn prehend_features prehend_physics prehend_body prehend_geometry prehend_resources
	@CXX=clang++ cmake -S tests/fuzz -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=None -DPREHEND_BUILD=$(abspath $(BUILD)) >/dev/null
	@cmake --build $(FUZZ_BUILD) -j$(JOBS)

fuzz: fuzz-build
	tests/fuzz/run $(FUZZ_BUILD) $(FUZZ_SECONDS)

test-fuzz: fuzz-build
	tests/fuzz/run $(FUZZ_BUILD) $(FUZZ_TEST_SECONDS)
# ---- end fuzzing

bench: build
	@scripts/fetch-test-models
	$(BUILD)/bin/prehend_bench --benchmark_counters_tabular=true
	scripts/bench-batch $(BUILD)

# The bundled default two-hand model (issues 5 and 15, docs/learning.md): the classifier with the
# best by-object F1 among those with by-object precision >= 0.95 (else the best precision), trained
# on the bundled synthetic crowd with the extended features (issue 15: the default set); its
# evaluation reports go to docs/default-model-*.json. The first release's seed-feature model is
# kept as models/seed-v1.model.json (for `--model models/seed-v1.model.json`, the seed pipeline).
CROWD_DB ?= data/synthetic/crowd.db  # opened read-only in effect; SQLite may leave -wal/-shm beside it (ignored)
DEFAULT_MODEL_FEATURES = --features extended --models data/synthetic/objects
default-model: build
	@# The selection rule (--classifier best) picks random-forest (the best by-object precision;
	@# none reaches 0.95), but its file is several MB and it is the slowest to score the 4M pairs
	@# (docs/predict.md): the bundled model is XGBoost, 30 rounds of depth 4, the runner-up by
	@# precision and the best by F1 (docs/learning.md has the figures).
	$(BUILD)/bin/prehend train --db $(CROWD_DB) --classifier xgboost --seed 1 --param xgboost.rounds=30 --param xgboost.max_depth=4 $(DEFAULT_MODEL_FEATURES) --out models/default.model.json
	$(BUILD)/bin/prehend evaluate --db $(CROWD_DB) --protocol by-object --repeats 5 --seed 1 --no-analysis $(DEFAULT_MODEL_FEATURES) --json docs/default-model-by-object.json
	$(BUILD)/bin/prehend evaluate --db $(CROWD_DB) --classifiers xgboost --protocol by-object --repeats 5 --seed 1 --no-analysis --param xgboost.rounds=30 --param xgboost.max_depth=4 $(DEFAULT_MODEL_FEATURES) --json docs/default-model-bundled-by-object.json
	$(BUILD)/bin/prehend evaluate --db $(CROWD_DB) --protocol paper --seed 1 $(DEFAULT_MODEL_FEATURES) --json docs/default-model-paper.json

# ---- issue 15: seed against extended features, by object (docs/learning.md, "Feature sets") ----
# Evaluates only (no model file is written); the JSON goes to docs/feature-ablation.json.
CROWD_OBJECTS ?= data/synthetic/objects
feature-ablation: build
	scripts/feature-ablation $(BUILD)/bin/prehend $(CROWD_DB) $(CROWD_OBJECTS) docs/feature-ablation.json

# ---- issue 19: the crowd ablation (docs/learning.md, "Old crowd against new crowd") ----------
# The old crowd (synth crowd --annotator v1) against the bundled one, seed and extended features,
# scored against the labels, the annotators' own judgement and the population truth.
crowd-ablation: build
	scripts/crowd-ablation $(BUILD)/bin/prehend docs/crowd-ablation.json

# The bundled synthetic dataset (data/synthetic, docs/annotator.md): `dataset` rebuilds it from
# its seeds in a temporary folder and compares every file byte for byte with the bundled copy;
# `dataset-update` rewrites the bundled copy (after a change to the generators or the crowd).
dataset: build
	@scripts/synthetic-dataset check $(BUILD)/bin/prehend

dataset-update: build
	@scripts/synthetic-dataset update $(BUILD)/bin/prehend

# ---- the C++ package (issue 20, docs/cpp-api.md): headers, libraries, the command, its bundled
# files and the CMake/pkg-config package into PREFIX.
PREFIX ?= /usr/local
.PHONY: install
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)
# ---- end C++ package

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.h')

clean:
	rm -rf $(BUILD) $(ASAN) $(FUZZ_BUILD) out

# ---- python (issue 20, docs/python.md): the `prehend` module for Debian's /usr/bin/python3 ----
# `make python` builds it into $(BUILD)/python (PYTHONPATH=$(BUILD)/python imports it); then
# `pip install ./python` into a venv installs it (docs/python.md). `make bench` also times it
# against the command line (scripts/bench-python).
.PHONY: python bench-python
python: configure
	@cmake --build $(BUILD) -j$(JOBS) --target prehend prehend_python prehend_python_files
	@echo "built $(BUILD)/python/prehend: PYTHONPATH=$(BUILD)/python /usr/bin/python3 -c 'import prehend'"

bench: bench-python
bench-python: python
	scripts/bench-python $(BUILD)
# ---- end python
