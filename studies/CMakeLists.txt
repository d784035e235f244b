# studies: the analysis applied to the seeds' diagrams (the coupled hoppers' section, the
# SemiQuad's gait check, walks and transverse study). Above analysis and diagrams, so that
# analysis stays generic (it depends on framework and systems only).
poincare_add_layer(NAME poincare_studies DEPS poincare_analysis poincare_diagrams)
