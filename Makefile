# Front door: `make run` and `make test` work on a fresh Debian 12 machine.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
# What the build, the programs and `make run` need (README, "Dependencies", says what each is for).
DEBIAN_PACKAGES := cmake make g++ pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev \
                   libgtest-dev libgmock-dev libbenchmark-dev libbullet-dev libsqlite3-dev \
                   libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc \
                   prometheus-cpp-dev libcivetweb-dev libspdlog-dev libssl-dev libsdbus-c++-dev \
                   libjs-chart.js
# What only the test suite needs on top; `make test` installs it, `make run` does not.
DEBIAN_TEST_PACKAGES := curl dbus-daemon clang libclang-rt-dev python3 python3-yaml prometheus chromium \
                        fonts-dejavu-core python3-websocket python3-grpcio python3-protobuf python3-pytest
# What only `make image` needs: podman builds the container image, mmdebstrap its Debian base.
DEBIAN_IMAGE_PACKAGES := podman mmdebstrap fuse-overlayfs uidmap
COMOTCTL := $(BUILD_DIR)/clients/comotctl/comotctl

.PHONY: deps test-deps print-debian-packages build run test bench reliability image knowledge-base policy \
        source-statistics comot-report paper outcomes clean

# install_missing PACKAGES: installs the ones dpkg does not have, as root or through sudo. Without
# root and sudo, or when apt-get fails (no network), it stops with one line naming the packages and
# the command that installs them; apt-get's own output is kept in a log it names.
define install_missing
	@missing=$$(for p in $(1); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q "install ok installed" || echo $$p; done); \
	[ -n "$$missing" ] || exit 0; \
	missing=$$(echo $$missing); \
	command="apt-get update && apt-get install --no-install-recommends $$missing"; \
	if [ "$$(id -u)" = 0 ]; then as_root=; \
	elif command -v sudo >/dev/null; then as_root=sudo; \
	else echo "make deps: missing Debian packages: $$missing; not root and no sudo, so install them as root with: $$command" >&2; exit 1; fi; \
	log=$$(mktemp -t comot-apt.XXXXXX.log); \
	echo "Installing missing Debian packages: $$missing"; \
	if ! { $$as_root env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	       $$as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; } >$$log 2>&1; then \
	  echo "make deps: could not install the missing Debian packages $$missing (apt-get's output: $$log); install them with: $$command" >&2; exit 1; fi; \
	rm -f $$log
endef

deps:
	$(call install_missing,$(DEBIAN_PACKAGES))

test-deps: deps
	$(call install_missing,$(DEBIAN_TEST_PACKAGES))

# The package lists, for the test that checks them against what the build really uses.
print-debian-packages:
	@echo $(DEBIAN_PACKAGES) $(DEBIAN_TEST_PACKAGES)

build: deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD_DIR) -j $(JOBS)

# Starts comotd with the artefacts built into it (database ./var/comot.db; reads open, mutating
# calls need COMOT_TOKEN); it prints its gRPC and HTTP addresses and serves until Ctrl-C.
run: build
	$(BUILD_DIR)/server/comotd --allow-anonymous-reads

# The engine demonstration (what `make run` did before the server).
.PHONY: demo
demo: build
	$(COMOTCTL) demo

test: test-deps build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	./bench/run_all.sh $(BUILD_DIR)

# The reliability suite's long form (issue 16; ctest runs the short one): every fuzz target to
# 1 000 000 executions, the crash test with 50 kills of comotd, the load bench at 200 streams × 60 s.
# About 40 min on 2 cores.
reliability: test-deps build
	./tests/reliability/fuzz/run_all_fuzzers.sh $(BUILD_DIR) 1000000
	COMOT_RELIABILITY_KILLS=50 $(BUILD_DIR)/tests/reliability/crash_test
	$(BUILD_DIR)/bench/load_bench

# The container image localhost/comot:latest (docker/Dockerfile: comotd + comot-gateway, non-root),
# built with podman on a Debian 12 base made locally by mmdebstrap; ~25 min on 2 cores. The smoke
# test of its file system: docker/smoke_test_image.sh.
image:
	$(call install_missing,$(DEBIAN_IMAGE_PACKAGES))
	./docker/build_image.sh

# Regenerates data/knowledge_base.json from its fixed seed (under a minute on 2 cores), then
# rebuilds so the binaries embed it.
knowledge-base: build
	$(COMOTCTL) kb train --out data/knowledge_base.json
	$(MAKE) build

# Trains the shipped CoMoT policy (2000 episodes, seed 1; about 2 minutes on 2 cores) and its
# learning curve, then rebuilds so the binaries embed it.
policy: build
	$(COMOTCTL) policy train --out data/comot_policy.json
	$(MAKE) build

# Summarises the labelled boid data set (4 M rows, the knowledge base's seed) per class and view:
# data/source_statistics.json, the boid side of every transfer library; then rebuilds to embed it.
source-statistics: build
	$(COMOTCTL) transfer source-statistics --out data/source_statistics.json
	$(MAKE) build

# Evaluates untuned, random search, hill-climbing and CoMoT on 200 held-out starts: docs/comot.md.
comot-report: build
	$(COMOTCTL) policy evaluate --report docs/comot.md

# The paper's experiments (Fig. 6–9, Tables 3–4, timings) on both platform simulations, 5 seeds:
# docs/results.md with its figures.
paper: build
	$(COMOTCTL) paper --out docs/results.md

# Do tuned robots swarm? Every method's tuned random configurations judged by the library-free
# ground truth, on both Pioneer deployments and the Sphero, 5 seeds: docs/outcomes.md (issue 12).
outcomes: build
	$(COMOTCTL) outcomes --out docs/outcomes.md

clean:
	rm -rf $(BUILD_DIR)
