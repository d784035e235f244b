# diagrams: builders that compose the seeds' diagrams from systems and models.
poincare_add_layer(NAME poincare_diagrams DEPS poincare_models)
