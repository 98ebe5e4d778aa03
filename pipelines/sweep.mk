# Stage 6: sensitivity sweeps (heart-sweep).
#   $(P)/ep/activated.vtu, $(ED_SURFACES), $(P)/params.yaml (the base, optional)
#   -> $(SWEEP)/design.csv, runs/NNN/ (params.yaml, curves.csv, log, status),
#      observations.csv, analysis/ (sensitivities.csv or svd_*.csv and ranking_*.csv, figures/)
# Settings: SWEEP_DESIGN (oat, grid or sigma: the 2n+1 points of the SVD), SWEEP_PARAMS (schema
# keys; empty: every parameter with a Table 1 range), SWEEP_LEVELS (oat, grid), SWEEP_SPACE (a
# space file with the keys, ranges and levels, instead of SWEEP_PARAMS).
SWEEP_DESIGN ?= oat
SWEEP_PARAMS ?=
SWEEP_LEVELS ?= 5
SWEEP_SPACE ?=
SWEEP := $(P)/sensitivity/$(SWEEP_DESIGN)
.PHONY: sensitivity

# One make writes the design, the next runs what it lists.
sensitivity:
	@$(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) P=$(P) $(SWEEP)/design.csv && \
	  $(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) P=$(P) $(SWEEP)/analysis/done

$(SWEEP)/design.csv: $(PARAMS) $(SWEEP_SPACE)
	$(BIN)/heart-sweep plan --design $(SWEEP_DESIGN) --levels $(SWEEP_LEVELS) \
	  $(if $(PARAMS),--params $(PARAMS)) $(if $(SWEEP_SPACE),--space $(SWEEP_SPACE)) \
	  $(if $(SWEEP_PARAMS),--parameters $(SWEEP_PARAMS)) -o $(SWEEP)

$(SWEEP)/%/status: $(SWEEP)/%/params.yaml $(MODEL) $(ED_SURFACES) $(call unloaded_of,$(MODEL))
	$(call run_folder,$(SWEEP)/$*,$(MODEL),$(ED_SURFACES))

$(SWEEP)/observations.csv: $(SWEEP)/design.csv $$(addsuffix /status,$$(call run_folders,$(SWEEP)))
	$(BIN)/heart-sweep collect $(SWEEP)

$(SWEEP)/analysis/done: $(SWEEP)/observations.csv
	$(BIN)/heart-sweep analyse $(SWEEP) && touch $@
