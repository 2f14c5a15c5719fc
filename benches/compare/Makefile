# C / C++ builds of benches/compare/run.sh (which passes the variables below); up-to-date checks by
# make, so a second run recompiles nothing unless a source, the CasADi C or the flags changed.
#   make -f benches/compare/Makefile OUT=... CASADI_SRC=... PIN_INC=... EIGEN_INC=... TARGETS
# Variants: native (-march=native, for timing) and v3 (-march=x86-64-v3, for callgrind: valgrind
# cannot run AVX-512 code).
SRC := $(dir $(lastword $(MAKEFILE_LIST)))
OUT ?= target/bench-compare
CASADI_SRC ?= $(OUT)/casadi-c
ifeq ($(origin CC),default)
CC := gcc
endif
ifeq ($(origin CXX),default)
CXX := g++
endif
FUNCS := centroidal_map centroidal_map_time_variation centroidal_map_and_time_variation \
         centroidal_momentum center_of_mass mass_matrix rnea aba
MARCH_native := -march=native
MARCH_v3 := -march=x86-64-v3
CFLAGS_CASADI := -O3
# The wheel's INTERFACE_COMPILE_DEFINITIONS (lib/cmake/pinocchio/pinocchioTargets.cmake), without
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: every template is instantiated here, nothing is linked.
PIN_DEFS := -DNDEBUG -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
            -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
CXXFLAGS_PIN := -std=c++17 -O3 $(PIN_DEFS) -isystem $(PIN_INC) -isystem $(EIGEN_INC) -I$(SRC)

.PHONY: casadi-native casadi-v3 pinocchio-native pinocchio-v3 FORCE
casadi-native: $(OUT)/casadi-native/casadi_bench
casadi-v3: $(OUT)/casadi-v3/casadi_bench
pinocchio-native: $(OUT)/pinocchio-native/pinocchio_bench
pinocchio-v3: $(OUT)/pinocchio-v3/pinocchio_bench

# A stamp per build that changes only when its command line or compiler does, so that a change of
# flags rebuilds and nothing else does.
$(OUT)/%/flags: FORCE
	@mkdir -p $(@D)
	@v=$*; case $$v in casadi-*) c="$(CC) $(CFLAGS_CASADI)";; *) c="$(CXX) $(CXXFLAGS_PIN)";; esac; \
	 m=$${v#*-}; [ $$m = native ] && c="$$c $(MARCH_native)" || c="$$c $(MARCH_v3)"; \
	 cc=$${c%% *}; echo "$$c | $$($$cc --version | head -n 1)" > $@.new; \
	 if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi

define casadi_variant
$(OUT)/casadi-$(1)/%.o: $(CASADI_SRC)/%.c $(OUT)/casadi-$(1)/flags
	$(CC) $(CFLAGS_CASADI) $(MARCH_$(1)) -c $$< -o $$@
$(OUT)/casadi-$(1)/casadi_bench: $(SRC)casadi_bench.c $(SRC)bench_common.h $(OUT)/casadi-$(1)/flags \
		$(FUNCS:%=$(OUT)/casadi-$(1)/%.o)
	$(CC) $(CFLAGS_CASADI) $(MARCH_$(1)) -I$(SRC) -I$(CASADI_SRC) $$< $(FUNCS:%=$(OUT)/casadi-$(1)/%.o) -lm -o $$@
endef
$(eval $(call casadi_variant,native))
$(eval $(call casadi_variant,v3))

define pinocchio_variant
$(OUT)/pinocchio-$(1)/pinocchio_bench: $(SRC)pinocchio_bench.cpp $(SRC)bench_common.h $(OUT)/pinocchio-$(1)/flags
	$(CXX) $(CXXFLAGS_PIN) $(MARCH_$(1)) $$< -o $$@.tmp && mv $$@.tmp $$@
endef
$(eval $(call pinocchio_variant,native))
$(eval $(call pinocchio_variant,v3))
