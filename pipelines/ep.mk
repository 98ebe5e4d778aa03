# Stages 2-3: synthetic fibres, then depolarisation and repolarisation times.
#   $(P)/mesh/mesh.vtu, surfaces.vtp -> $(P)/ep/fibred.vtu (cell transmural, fibre)
#   + $(P)/onsets.csv -> $(P)/ep/activated.vtu (point activation_ms, repolarisation_ms),
#                        $(P)/ep/activation.csv (summary)
# onsets.csv: x_mm,y_mm,z_mm,t_ms or region,t_ms; without one, both endocardia start at t = 0
# (standing in for the Purkinje network). Settings: CONDUCTION_VELOCITY (mm/s along fibres),
# ANISOTROPY (r), EPI_ANGLE and ENDO_ANGLE (deg), ACTIVATE_ARGS (more heart-activate options).
CONDUCTION_VELOCITY ?= 900
ANISOTROPY ?= 0.3
EPI_ANGLE ?= -70
ENDO_ANGLE ?= 70
ACTIVATE_ARGS ?=
ONSETS := $(firstword $(wildcard $(P)/onsets.csv) $(P)/ep/default_onsets.csv)
# $(call heart_fibres,MESH,SURFACES,OUT) and $(call heart_activate,FIBRED,SURFACES,OUT,SUMMARY)
heart_fibres = $(BIN)/heart-fibres $(1) --surfaces $(2) --epi-angle $(EPI_ANGLE) \
  --endo-angle $(ENDO_ANGLE) -o $(3)
heart_activate = $(BIN)/heart-activate $(1) --onsets $(ONSETS) --surfaces $(2) \
  --velocity $(CONDUCTION_VELOCITY) --anisotropy $(ANISOTROPY) --period $(PERIOD) \
  $(ACTIVATE_ARGS) -o $(3) --summary $(4)
.PHONY: fibres activation

fibres: $(P)/ep/fibred.vtu
activation: $(P)/ep/activated.vtu

$(P)/ep:
	mkdir -p $@

$(P)/ep/default_onsets.csv: | $(P)/ep
	printf 'region,t_ms\nlv,0\nrv,0\n' > $@

$(P)/ep/fibred.vtu: $(ED_MESH) $(ED_SURFACES) | $(P)/ep
	$(call heart_fibres,$(ED_MESH),$(ED_SURFACES),$@)

$(P)/ep/activated.vtu $(P)/ep/activation.csv &: $(P)/ep/fibred.vtu $(ONSETS) $(ED_SURFACES)
	$(call heart_activate,$<,$(ED_SURFACES),$(P)/ep/activated.vtu,$(P)/ep/activation.csv)
