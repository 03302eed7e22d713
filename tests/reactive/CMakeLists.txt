# Tests of the reactive layer.
