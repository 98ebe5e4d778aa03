# Stage 4: ventricular volume curves and their observations.
#   $(P)/fields/frame_*.mha | .nii.gz + $(P)/mesh/mesh.vtu, surfaces.vtp   (VOLUME_INPUT=fields)
#   $(P)/lv/frame_*.vt[kp], $(P)/rv/frame_*.vt[kp]                      (VOLUME_INPUT=surfaces)
#   $(P)/series.pvd + $(P)/mesh/mesh.vtu, surfaces.vtp                  (VOLUME_INPUT=series)
# -> $(P)/volumes/volumes.csv -> $(P)/volumes/observations.csv

ED_MESH ?= $(P)/mesh/mesh.vtu
ED_SURFACES ?= $(P)/mesh/surfaces.vtp
VOLUMES := $(P)/volumes/volumes.csv
OBSERVATIONS := $(P)/volumes/observations.csv
.PHONY: volumes observations

FIELDS := $(sort $(wildcard $(P)/fields/frame_*.mha $(P)/fields/frame_*.nii.gz))
LV_SURFACES := $(sort $(wildcard $(P)/lv/frame_*.vtk $(P)/lv/frame_*.vtp))
RV_SURFACES := $(sort $(wildcard $(P)/rv/frame_*.vtk $(P)/rv/frame_*.vtp))

ifeq ($(VOLUME_INPUT),fields)
VOLUME_DEPS := $(ED_MESH) $(ED_SURFACES) $(FIELDS)
VOLUME_ARGS := --mesh $(ED_MESH) --surfaces $(ED_SURFACES) --fields $(FIELDS) --period $(PERIOD)
else ifeq ($(VOLUME_INPUT),surfaces)
VOLUME_DEPS := $(LV_SURFACES) $(RV_SURFACES)
VOLUME_ARGS := $(if $(LV_SURFACES),--lv $(LV_SURFACES)) $(if $(RV_SURFACES),--rv $(RV_SURFACES)) --period $(PERIOD)
else ifeq ($(VOLUME_INPUT),series)
VOLUME_DEPS := $(ED_MESH) $(ED_SURFACES) $(P)/series.pvd
VOLUME_ARGS := --mesh $(ED_MESH) --surfaces $(ED_SURFACES) --series $(P)/series.pvd --period $(PERIOD)
else
$(error VOLUME_INPUT=$(VOLUME_INPUT): expected fields, surfaces or series)
endif

volumes: $(VOLUMES)
observations: $(OBSERVATIONS)

$(P)/volumes:
	mkdir -p $@

$(VOLUMES): $(VOLUME_DEPS) | $(P)/volumes
	$(BIN)/heart-volumes $(VOLUME_ARGS) -o $@

$(OBSERVATIONS): $(VOLUMES)
	$(BIN)/heart-observe $< --period $(PERIOD) -o $@
