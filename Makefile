# The two commands of the README's quick start, and their parts.
#   make demo   installs what is needed, builds, and runs the demo
#   make test   installs what is needed, builds, and runs every test
#               (normal build, sanitizer build, fuzzers)
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: demo test setup build build-asan unit unit-asan fuzz bench clean

setup:
	./scripts/setup.sh

build: setup
	cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)
	cmake --build build -j $(JOBS)

build-asan: setup
	cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTAKEOFF_SANITIZE=ON \
	  -DTAKEOFF_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build build-asan -j $(JOBS)

unit: build
	ctest --test-dir build --output-on-failure -j $(JOBS)

unit-asan: build-asan
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	  ctest --test-dir build-asan --output-on-failure -j $(JOBS)

fuzz: setup
	./scripts/run_fuzzers.sh

test: unit unit-asan fuzz

demo: build
	./scripts/demo.sh

bench: build
	./scripts/run_benchmarks.sh

clean:
	rm -rf build build-asan build-fuzz demo-output
