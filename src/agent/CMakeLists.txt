# Filled in by the agent layer.
