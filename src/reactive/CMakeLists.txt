# Filled in by the reactive layer.
