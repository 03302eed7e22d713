# Filled in by the experiments layer.
