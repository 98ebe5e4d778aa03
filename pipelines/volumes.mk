# Stage 4: ventricular volume curves and their observations.
#   $(P)/fields/frame_*.mha | .nii.gz + $(P)/mesh/mesh.vtu, surfaces.vtp   (VOLUME_INPUT=fields)
#   $(P)/lv/frame_*.vt[kp], $(P)/rv/frame_*.vt[kp]                      (VOLUME_INPUT=surfaces)
#   $(P)/series.pvd + $(P)/mesh/mesh.vtu, surfaces.vtp                  (VOLUME_INPUT=series)
# -> $(P)/volumes/volumes.csv -> $(P)/volumes/observations.csv
# or the patient's own table $(P)/volumes.csv (VOLUME_INPUT=table: frame,t_s,V_LV_mL,V_RV_mL
# at the image frames, one beat; flows optional) -> $(P)/volumes/observations.csv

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
else ifeq ($(VOLUME_INPUT),table)
VOLUMES := $(P)/volumes.csv
else
$(error VOLUME_INPUT=$(VOLUME_INPUT): expected fields, surfaces, series or table)
endif

volumes: $(VOLUMES)
observations: $(OBSERVATIONS)

$(P)/volumes:
	mkdir -p $@

ifeq ($(VOLUME_INPUT),table)
# (A synthetic patient's truth.yaml makes it instead: pipelines/demo.mk.)
ifeq ($(wildcard $(P)/truth.yaml),)
$(VOLUMES):
	@echo "$@: missing: VOLUME_INPUT=table expects the observed volume curve there" \
	  "(frame,t_s,V_LV_mL,V_RV_mL at the image frames, one beat)" >&2; exit 2
endif
else
$(VOLUMES): $(VOLUME_DEPS) | $(P)/volumes
	$(BIN)/heart-volumes $(VOLUME_ARGS) -o $@
endif

$(OBSERVATIONS): $(VOLUMES) | $(P)/volumes
	$(BIN)/heart-observe $< --period $(PERIOD) -o $@
