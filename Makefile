# The two commands a newcomer needs (see README.md):
#   make demo   install the Debian packages (root or sudo), build, run the
#               evaluation on a generated default data set
#   make test   build and run the whole test suite (C++ and Python)
# and, for Python users:
#   make python build the Python package and install it (see README.md, Python)
BUILD ?= build
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
DEMO_DIR ?= $(BUILD)/demo
# libassimp-dev is for one test only (the comparison with the former Assimp
# FBX path, tests/io/fbx_assimp_test.cpp); the library does not use it.
DEBIAN_PACKAGES = cmake g++ make libeigen3-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libdeflate-dev \
                  libgtest-dev libbenchmark-dev libtbb-dev libassimp-dev libcpp-httplib-dev clang-format clang-tidy \
                  nodejs chromium fonts-dejavu-core \
                  python3-dev python3-numpy pybind11-dev python3-pybind11 python3-scipy python3-pytest \
                  python3-distributed python3-dask python3-pandas
# The browser tests' npm packages (playwright-core, driving the system
# chromium), installed from the committed lockfile.
BROWSER_TEST_MODULES = tests/browser/node_modules/.package-lock.json
# The Python the package is built for and installed into: the active virtual
# environment's, else Debian's (the one python3-numpy belongs to).
PYTHON ?= $(if $(VIRTUAL_ENV),$(VIRTUAL_ENV)/bin/python3,/usr/bin/python3)

.PHONY: deps browser-deps configure build demo test bench paper bandai install python \
        python-uninstall clean format format-check tidy

# Installs only what is missing, so it needs root (or sudo) only the first time.
deps:
	@missing=$$(for p in $(DEBIAN_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages: $$missing"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq $$missing; \
	fi
	@# Debian's nodejs comes without npm (other node builds bring their own).
	@if ! command -v npm >/dev/null 2>&1; then \
	  echo "Installing Debian package: npm"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq npm; \
	fi
	@$(MAKE) --no-print-directory browser-deps

# npm ci only when the lockfile changed since the last install.
browser-deps: $(BROWSER_TEST_MODULES)
$(BROWSER_TEST_MODULES): tests/browser/package.json tests/browser/package-lock.json
	npm ci --prefix tests/browser --no-audit --no-fund

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job on the built-in default: synthetic takes with known ground
# truth, evaluated like the paper's data set.
demo: build
	$(BUILD)/motionsim synth --out $(DEMO_DIR)/takes
	$(BUILD)/motionsim evaluate $(DEMO_DIR)/takes --report $(DEMO_DIR)/report
	@echo "Report: $(DEMO_DIR)/report/report.html"

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

bench: build
	$(BUILD)/bench/motionsim_metrics_bench
	$(BUILD)/bench/motionsim_warp_bench
	$(BUILD)/bench/motionsim_index_bench
	$(BUILD)/bench/motionsim_synth_bench
	@if [ -d $(BUILD)/python/motionsim ]; then \
	  PYTHONPATH=$(BUILD)/python $(PYTHON) bench/python_bench.py --build $(BUILD); fi

# The paper's Table 1 and Tables 2-3 on its own data set (48 takes).
paper: build
	$(BUILD)/motionsim evaluate ../shared/data/bcu-mocap/fbx --report $(BUILD)/paper-report

# Table 1 and the claims on a second studio's captures: the Bandai Namco
# Research Motion dataset subset (CC BY-NC 4.0, ../shared/data/bandai-namco),
# every take, labelled from a manifest made from its file names (written
# into $(BUILD)/bandai, never into the data folder); movement = content_style,
# then movement = content (styles mixed). docs/evaluation.md shows the
# results. BANDAI_JOINT_MAP=FILE adds --joint-map FILE for the rig.
BANDAI ?= ../shared/data/bandai-namco/dataset-2
BANDAI_OUT ?= $(BUILD)/bandai
# 1000 resamples, as docs/evaluation.md gives them (about a minute per label
# column on 2 cores); BANDAI_BOOTSTRAP=0 gives the point values alone.
BANDAI_BOOTSTRAP ?= 1000
BANDAI_JOINT_MAP ?=
bandai: build
	mkdir -p $(BANDAI_OUT)
	python3 scripts/bandai_labels.py $(BANDAI) $(BANDAI_OUT)/labels.csv
	for column in content_style content; do \
	  $(BUILD)/motionsim evaluate $(BANDAI) --labels $(BANDAI_OUT)/labels.csv --label-column $$column \
	    $(if $(BANDAI_JOINT_MAP),--joint-map $(BANDAI_JOINT_MAP)) --bootstrap $(BANDAI_BOOTSTRAP) \
	    --report $(BANDAI_OUT)/$$column > $(BANDAI_OUT)/$$column.md || exit 1; \
	done
	@echo "Reports: $(BANDAI_OUT)/content_style/report.html, $(BANDAI_OUT)/content/report.html"

install: build
	cmake --install $(BUILD)

# The Python package, built for $(PYTHON) and installed where it finds it
# (python/install.py says where). An existing BUILD folder keeps its
# build type; only the extension is (re)built.
python: deps
	cmake -S . -B $(BUILD) $(if $(wildcard $(BUILD)/CMakeCache.txt),,-DCMAKE_BUILD_TYPE=Release) \
	  -DMOTIONSIM_BUILD_PYTHON=ON -DPython3_EXECUTABLE=$(PYTHON)
	cmake --build $(BUILD) -j $(JOBS) --target motionsim_python
	$(PYTHON) python/install.py $(BUILD)/python/motionsim

python-uninstall:
	$(PYTHON) python/install.py --uninstall

clean:
	rm -rf $(BUILD)

# Every C++ source under version control, formatted by .clang-format (Debian's
# clang-format 14); .ci/run fails on any file that `make format` would change.
FORMAT_SOURCES = $(shell git ls-files '*.cpp' '*.h')
format:
	clang-format -i $(FORMAT_SOURCES)

format-check:
	@clang-format --dry-run -Werror $(FORMAT_SOURCES) && echo "clang-format: $(words $(FORMAT_SOURCES)) files formatted"

# clang-tidy (Debian's clang-tidy 14, run-clang-tidy) over the library's
# sources (src/), with the checks in .clang-tidy (which says what is left
# out and why), reading the build's compile_commands.json (the top
# CMakeLists.txt sets CMAKE_EXPORT_COMPILE_COMMANDS). Fails on any finding.
# A make target, not a CI step: it parses every source with Eigen and the
# standard library again: 514 s of CPU for the 75 sources (about 7 s each),
# so about 4.5 minutes on 2 idle cores, and it took 40 minutes on the shared
# 2-core machine at a load average of 15-20 (/usr/bin/time on the command
# below), on top of every CI run's build and tests. Run it before sending a
# change to src/. (The compile database holds GCC-only warning flags, hence
# -Wno-unknown-warning-option.)
tidy: configure
	run-clang-tidy -p $(BUILD) -quiet -j $(JOBS) -extra-arg=-Wno-unknown-warning-option '$(CURDIR)/src/.*\.cpp$$'
