# Prehend: the two-command quick start is `make run` and `make test`.
JOBS  ?= 2
BUILD ?= build
ASAN  ?= build-asan
CMAKE_FLAGS ?=

.PHONY: deps configure build run test test-asan bench format clean web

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

run: build
	@mkdir -p out
	$(BUILD)/bin/prehend info examples/housing.step
	@$(BUILD)/bin/prehend info examples/housing.step --json > out/info.json
	@echo "wrote out/info.json"

# The whole suite, then the parsers' malformed-input corpus again under ASan + UBSan.
test: build test-asan
	@scripts/fetch-test-models
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

test-asan: configure
	@cmake -S . -B $(ASAN) -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O1 -DPREHEND_SANITIZE=ON -DPREHEND_BUILD_BENCH=OFF >/dev/null
	@cmake --build $(ASAN) -j$(JOBS) --target prehend prehend_cli_tests
	ASAN_OPTIONS=detect_leaks=0 ctest --test-dir $(ASAN) --output-on-failure -j$(JOBS) -R 'Malformed|Odd'

bench: build
	@scripts/fetch-test-models
	$(BUILD)/bin/prehend_bench --benchmark_counters_tabular=true

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.h')

clean:
	rm -rf $(BUILD) $(ASAN) out
