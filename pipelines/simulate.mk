# Stage 5: the forward beat.
#   $(P)/ep/activated.vtu, $(P)/mesh/surfaces.vtp (+ $(P)/params.yaml, optional: every
#   parameter not in it takes its default; heart-simulate --print-defaults lists them)
#   -> $(P)/sim/curves.csv (volumes, pressures, flows, phases per step), $(P)/sim/beat.csv
#      (EDV, ESV, EF, peak pressures, stroke work, power; solver figures)
# Settings: BEATS (number of beats), SIMULATE_ARGS (more heart-simulate options, e.g.
# --series $(P)/sim/series.pvd --every 4).
BEATS ?= 1
SIMULATE_ARGS ?=
PARAMS := $(wildcard $(P)/params.yaml)
# $(call heart_beat,MESH,SURFACES,PARAMS,FOLDER): FOLDER/curves.csv and beat.csv
heart_beat = $(LAUNCHER) $(BIN)/heart-simulate --mesh $(1) --surfaces $(2) \
  $(if $(3),--params $(3)) --beats $(BEATS) $(SIMULATE_ARGS) -o $(4)/curves.csv \
  --summary $(4)/beat.csv

# $(call run_folder,FOLDER,MESH,SURFACES): one run of a sweep or a calibration, from
# FOLDER/params.yaml. The run leaves its log, its exit code in FOLDER/status, and curves.csv
# only if it succeeded; a failed run does not stop make (the step that reads the runs names
# it). Delete a run's status to run it again.
define run_folder
	@rm -f $(1)/curves.csv $(1)/beat.csv $(1)/status
	@$(call heart_beat,$(2),$(3),$(1)/params.yaml,$(1)) > $(1)/log 2>&1; \
	  code=$$?; echo $$code > $(1)/status.tmp && mv $(1)/status.tmp $(1)/status; \
	  echo "$(1): exit $$code$$(grep -m1 -o 'LV: EDV.*EF [0-9.]*%' $(1)/log | sed 's/^/, /')"
endef
.PHONY: beat

beat: $(P)/sim/curves.csv

$(P)/sim:
	mkdir -p $@

$(P)/sim/curves.csv $(P)/sim/beat.csv &: $(P)/ep/activated.vtu $(ED_SURFACES) $(PARAMS) | $(P)/sim
	$(call heart_beat,$<,$(ED_SURFACES),$(PARAMS),$(P)/sim)
